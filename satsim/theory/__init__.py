"""Independent references (closed forms, plate theory) that the MuJoCo models are checked against."""
