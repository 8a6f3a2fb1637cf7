"""Pipeline stage: one module per method family, each scenario -> model -> simulation ->
analysis -> a result record (no files). ``frf``: sine_dwell, multisine and
frequency_domain (``run_case`` -> CaseResult); ``runup``: run_up (``run_runup`` ->
RunUpResult)."""
