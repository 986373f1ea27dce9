"""Optimisers behind one small problem interface; they know nothing about suspensions."""
