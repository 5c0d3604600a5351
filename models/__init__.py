"""Example models (importable; each computes in ``compute`` and plots in ``plot``).

* ``jeffcott_journal`` -- rigid / Jeffcott rotor on two plain journal bearings (whirl onset)
* ``laval_floating_ring`` -- Laval rotor on two full-floating ring bearings
* ``turbocharger`` -- 20 kg turbocharger rotor on semi-floating rings and a thrust bearing,
  bearing-model levels V1-V4
"""
