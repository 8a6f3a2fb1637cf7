"""Output stage, one package per product: frf/, runup/, modes/, compare/, logs/ (MCAP and
Rerun); shared: provenance (versions and settings every output records), run_folder
(atomic folders), uff_common, progress (bars), replay."""
