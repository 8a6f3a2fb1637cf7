"""One PNG per verification case: the model's values beside the reference's, and their error."""

from __future__ import annotations

import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from satsim.verify.cases import CaseResult


def case_figure(path: Path, result: CaseResult) -> None:
    s = result.series
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 5), sharex=True,
                                      gridspec_kw={"height_ratios": [2, 1]})
    many = len(s.x) > 12
    style = {"lw": 1.2} if many else {"marker": "o", "ls": "none"}
    ref_style = ({"lw": 2.5, "alpha": 0.4} if many
                 else {"marker": "s", "ls": "none", "mfc": "none", "ms": 9})
    top.plot(s.x, s.reference, color="k", label=s.reference_label, **ref_style)
    top.plot(s.x, s.model, color="C0", label=s.model_label, **style)
    top.set_ylabel(s.ylabel)
    top.legend(fontsize=8)
    db = "dB" in s.ylabel
    err = (np.asarray(s.model) - np.asarray(s.reference) if db
           else 100 * (np.asarray(s.model) / np.asarray(s.reference) - 1))
    bottom.plot(s.x, err, color="C3", **style)
    bottom.axhline(0.0, color="k", lw=0.5)
    bottom.set_ylabel(f"{s.model_label} - {s.reference_label} (dB)" if db else "error (%)")
    bottom.set_xlabel(s.xlabel)
    verdict = "pass" if result.passed else "FAIL"
    fig.suptitle(textwrap.fill(f"{result.case}: {result.title} ({verdict})", 95), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
