"""Rotor models: linear Timoshenko shaft elements with disks and unbalance (``timoshenko``)
and prescribed speed profiles (``speed``). Pure numpy; no Exudyn import."""
from .timoshenko import (DOF_NAMES, DOFS_PER_NODE, ShaftSection, Disk, Unbalance, Rotor,
                         RotorMatrices, element_matrices, assemble, gravity_load,
                         unbalance_force, dof_index, whirl_eigenvalues)
from .speed import ConstantSpeed, LinearRunUp, check_speed_profile

__all__ = ["DOF_NAMES", "DOFS_PER_NODE", "ShaftSection", "Disk", "Unbalance", "Rotor",
           "RotorMatrices", "element_matrices", "assemble", "gravity_load", "unbalance_force",
           "dof_index", "whirl_eigenvalues", "ConstantSpeed", "LinearRunUp",
           "check_speed_profile"]
