"""Load the MathJax copy vendored in ``book/_static/mathjax`` exactly once.

``sphinx.ext.mathjax`` loads it (deferred, on pages that contain math) through
``mathjax_path`` in ``_config.yml``. jupyter-book 1.x, however, also appends every
``*.js`` file under ``_static`` to ``html_js_files``, which would load MathJax a
second time, synchronously, on every page. This extension removes those entries.
"""

from __future__ import annotations

VENDORED_PREFIX = "mathjax/"


def _filename(entry) -> str:
    # html_js_files entries are either "name.js" or ("name.js", {attributes}).
    return entry[0] if isinstance(entry, (tuple, list)) else entry


def _drop_vendored_scripts(app, config) -> None:
    config.html_js_files = [
        entry
        for entry in config.html_js_files
        if not _filename(entry).startswith(VENDORED_PREFIX)
    ]
    if not str(config.mathjax_path).startswith(VENDORED_PREFIX):
        raise ValueError(
            "local_mathjax: set sphinx.config.mathjax_path to "
            f"'{VENDORED_PREFIX}tex-mml-chtml.js' in _config.yml, "
            f"not {config.mathjax_path!r} (which would need the network)"
        )


def setup(app):
    app.connect("config-inited", _drop_vendored_scripts)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
