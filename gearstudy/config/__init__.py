"""Layer 4 of gearstudy: study configurations and the results layout.

- :mod:`.study`: a study's config: loading, schema validation, physical checks, derived sizes;
- :mod:`.envelope`: the ``envelope``, ``turbulence`` and ``tolerances`` sections;
- :mod:`.layout`: every file a study writes, named in one place (:class:`Layout`);
- :mod:`.schema_doc`: the configuration reference, generated from the JSON schemas;
- :mod:`.dictionary`: the data dictionary, every output column and JSON key with unit and meaning.

Imports nothing numba-compiled at module level, so that building the Snakemake DAG stays fast.
"""
from gearstudy.core.lazy import attach

__getattr__, __dir__, __all__ = attach(__name__, submodules=("study", "envelope", "layout", "schema_doc", "dictionary"),
                                       names={
    "study": ["load_config", "validate", "check_config", "base_pair", "study_train", "is_train", "solver_options"],
    "layout": ["Layout"],
})
