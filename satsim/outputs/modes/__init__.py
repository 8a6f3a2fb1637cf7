"""The modes product of ``satsim modes``: mode-shape PNGs (plots), UFF datasets 15/55/82
(uff) and the Rerun recording of the mode shapes (recording)."""
