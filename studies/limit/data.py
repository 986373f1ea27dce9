"""The best atlas networks of each number of reactive elements K at 20 m/s (ideal motor), shipped so
that ``hmdv pareto --limit`` fronts them without an atlas run.

Provenance: the networks are those the README's immittance-bound section names as the best of each K
in the atlas (``hmdv atlas`` and ``hmdv atlas --box wide``, 720 networks of one resistor and up to four
reactive elements, at :meth:`OperatingPoint.at() <formulations.operating_point.OperatingPoint.at>`):
wide box ``R + C1``, ``C1 + (R | L1)``, ``L1 + C1 + (R | L2)``, ``C1 | (C2 + (L1 | (R + L2)))``;
paper box the capacitor banks ``R | C1``, ``R | C1 | C2``, ``R | C1 | C2 | C3``,
``R | C1 | C2 | C3 | C4``. Each was solved again on the Table 2 problem by the atlas's own task
(:func:`studies.atlas.solve.solve_network`: 16 scrambled Sobol starts plus the kind-wise corners,
IPOPT, the numpy re-evaluation) on commit b0eec77; ``J`` and ``values`` (SI: ohm, H, F) are its
optimum, which the fronts use as anchor hints. The ranking was checked against full atlas runs
(``docs/limit_fronts.rst``).
"""
from __future__ import annotations

#: the operating point of the runs these come from (``OperatingPoint.at().to_dict()``, paper box)
OPERATING_POINT = {'speed_m_s': 20.0,
 'noise_intensity': 0.4764,
 'baseline_damping_Ns_per_m': 860.6,
 'motor_constant': 0.9801,
 'coil_resistance_ohm': 0.0,
 'coil_inductance_H': 0.0,
 'box': {'name': 'paper',
         'inductance_H': [1e-09, 0.8],
         'capacitance_F': [1e-09, 0.8],
         'resistance_ohm': [1e-09, 1000.0],
         'damping_Ns_per_m': [10.0, 100000.0]},
 'vehicle': {'sprung_mass_kg': 320.0,
             'stator_mass_kg': 35.0,
             'rotor_tyre_mass_kg': 40.0,
             'spring_N_per_m': 22000.0,
             'motor_stiffness_N_per_m': 3850000.0,
             'tyre_stiffness_N_per_m': 190000.0,
             'thrust_N_per_A': 0.99,
             'emf_V_s_per_m': 0.99,
             'magnetic_stiffness_N_per_m': 0.0,
             'coil_resistance_ohm': 0.0,
             'coil_inductance_H': 0.0},
 'road': {'speed_m_s': 20.0,
          'roughness_m3': 0.000256,
          'lower_wavenumber_per_m': 0.011,
          'reference_wavenumber_per_m': 0.1,
          'noise_intensity': 0.4764}}
#: box -> rows {name, netlist, K, J, values (SI)}
BEST = {'wide': [{'name': 'R + C1',
           'netlist': 'a-c:R c-b:C1',
           'K': 1,
           'J': 0.819438462,
           'values': {'R': 0.0006033616708, 'C1': 419.0200609}},
          {'name': 'C1 + (R | L1)',
           'netlist': 'a-c:C1 c-b:R c-b:L1',
           'K': 2,
           'J': 0.804254313,
           'values': {'C1': 233.2444079, 'R': 0.0006114564431, 'L1': 0.0001039532932}},
          {'name': 'L1 + C1 + (R | L2)',
           'netlist': 'a-c:L1 c-d:C1 d-b:R d-b:L2',
           'K': 3,
           'J': 0.802936077,
           'values': {'L1': 6.368085414e-07, 'C1': 222.4070019, 'R': 0.0006280331154, 'L2': 0.0001128469083}},
          {'name': 'C1 | (C2 + (L1 | (R + L2)))',
           'netlist': 'a-b:C1 a-c:C2 c-b:L1 c-d:R d-b:L2',
           'K': 4,
           'J': 0.801103564,
           'values': {'C1': 2.047697953,
                      'C2': 221.4318239,
                      'L1': 0.0001184301818,
                      'R': 0.0006373615618,
                      'L2': 1.718338453e-06}}],
 'paper': [{'name': 'R | C1',
            'netlist': 'a-b:R a-b:C1',
            'K': 1,
            'J': 0.878847492,
            'values': {'R': 0.0007973739237, 'C1': 0.7999998058}},
           {'name': 'R | C1 | C2',
            'netlist': 'a-b:R a-b:C1 a-b:C2',
            'K': 2,
            'J': 0.871860837,
            'values': {'R': 0.0007656689228, 'C1': 0.7999998339, 'C2': 0.7999998339}},
           {'name': 'R | C1 | C2 | C3',
            'netlist': 'a-b:R a-b:C1 a-b:C2 a-b:C3',
            'K': 3,
            'J': 0.869250322,
            'values': {'R': 0.0007460516356, 'C1': 0.7999981564, 'C2': 0.7999981564, 'C3': 0.7999981565}},
           {'name': 'R | C1 | C2 | C3 | C4',
            'netlist': 'a-b:R a-b:C1 a-b:C2 a-b:C3 a-b:C4',
            'K': 4,
            'J': 0.869016408,
            'values': {'R': 0.0007399447327,
                       'C1': 0.6878559156,
                       'C2': 0.688040953,
                       'C3': 0.6880409431,
                       'C4': 0.6880407069}}]}
