"""The equations of motion: the paper's 1-DOF model, the physical 1-DOF model and the 2-DOF quarter car."""
