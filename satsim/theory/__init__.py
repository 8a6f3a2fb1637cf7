"""Independent references that the MuJoCo models are checked against (closed forms, plate
theory, the shell FE of the cube, rigid and spinning platforms on legs, the documented wheel
unit): nothing in modelgen or simulation imports them, and they take nothing from modelgen's
geometry."""
