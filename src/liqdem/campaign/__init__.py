"""Campaigns: a grid of cases run as independent tasks on ``dask.distributed``.

The grid is a SPEC file (YAML or TOML; its fields and checks: :mod:`liqdem.campaign.spec`); running it:
:mod:`liqdem.campaign.run`; combining the cases: :mod:`liqdem.campaign.combine`.

Samples are prepared once per distinct preparation (seed, scale, sample, mu_prep, ...) as tasks of
their own, in ``OUT/samples/`` or in the folder named by an optional top-level ``samples:`` field
(relative to the SPEC file; two campaigns that name the same folder share their samples).  Each case
then runs ``api.run_case`` on its sample in its own directory ``OUT/cases/<key>/`` (``<test>.nc``).
A case whose ``<test>.nc`` validates against the schema (and was made with the same configuration) is
skipped, and a case killed part way continues from its checkpoint, so a campaign is resumable; on a
machine without the case folders, the cases done in an earlier combined file are carried over
(``--carry-from``, :mod:`liqdem.campaign.carry`).  A failing case (or a failing preparation, which fails the cases
that need it) is reported with its error; the others go on; failures are listed in
``OUT/failures.json``.

The combined result ``OUT/<name>.nc`` (schema kind ``campaign``) is a CF-style xarray Dataset with
the gridded names as dimensions (and coordinates), one scalar summary per case as variables
(``q_peak``, ``p_final``, ``void_ratio_before_shear``, ``initial_liquefaction_cycle``, ...; NaN where
a case failed or is missing) and ``status`` (0 done, 1 failed, 2 missing).  Every numeric variable
has a ``units`` attribute.  It is written atomically (temporary file + ``os.replace``).

``--scheduler ADDRESS`` is probed (:func:`liqdem.preflight.check_scheduler`) before anything
runs, so an unreachable scheduler is one line, not a half-minute wait and a traceback.
"""

from .combine import (COORD_ATTRS, PROFILE_SHELLS, SAMPLE_VARS, SUMMARY_VARS, combine, done_values,  # noqa: F401
                      liquefied_n_l, sample_measures)
from .run import is_done, prepare_one, prepare_samples, run_campaign, run_one, sample_done  # noqa: F401
from .spec import (GRID_DEFAULTS, GRID_NAMES, OVERRIDES, CampaignSpec, case_kwargs, load_spec,  # noqa: F401
                   parse_selection, parse_spec, sample_file_of, selected)

__all__ = ["COORD_ATTRS", "PROFILE_SHELLS", "SAMPLE_VARS", "SUMMARY_VARS", "combine", "done_values", "liquefied_n_l",
           "sample_measures", "is_done", "run_campaign", "run_one", "prepare_one", "prepare_samples", "sample_done", "GRID_DEFAULTS",
           "GRID_NAMES", "OVERRIDES", "CampaignSpec", "case_kwargs", "load_spec", "parse_selection", "parse_spec",
           "sample_file_of", "selected"]
