"""The topology atlas: every network of one resistor and at most four reactive elements.

:func:`enumerate_networks` lists them (each once, up to graph isomorphism keeping the
terminal pair and up to the order of the blocks of a series connection, which changes the
graph but no element's current or voltage), :func:`canonical_name` names any series-parallel
or bridge netlist, :func:`replace_elements` and :func:`reduction_candidates` say what an
optimum reduces to when elements sit on a bound. :mod:`.count` counts the same networks by
generating functions, independently of the enumeration.
"""
from formulations.atlas.enumerate import AtlasNetwork, enumerate_networks
from formulations.atlas.names import canonical_name
from formulations.atlas.reduce import reduction_candidates, replace_elements

__all__ = ["AtlasNetwork", "canonical_name", "enumerate_networks", "reduction_candidates", "replace_elements"]
