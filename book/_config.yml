# Jupyter Book 1 configuration of the relcourse course book.
# Build (strict; fails on any warning or broken reference):
#   jupyter-book build book -W -n --keep-going      (or: relcourse book)
# Everything is served from the build folder: no CDN, works offline.
title: "relcourse: seeing special relativity"
author: the relcourse contributors
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns: [_build, Thumbs.db, .DS_Store, "**.ipynb_checkpoints", "_ext", "README.md"]

execute:
  # Notebooks run at every build, never from stored outputs.
  execute_notebooks: force
  timeout: 600
  allow_errors: false
  stderr_output: show
  run_in_temp: false

parse:
  myst_enable_extensions: [colon_fence, dollarmath, amsmath, substitution]

bibtex_bibfiles: [references.bib]

html:
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false
  home_page_in_navbar: true
  extra_footer: >-
    Code MIT licensed. Physics after Bajaj, Terrell, Penrose and others: see the bibliography.

launch_buttons:
  thebe: false
  binderhub_url: ""
  jupyterhub_url: ""
  colab_url: ""

latex:
  latex_documents:
    targetname: relcourse.tex

sphinx:
  local_extensions:
    relcourse_book: _ext
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.autosummary
    - sphinx.ext.napoleon
    - sphinx.ext.mathjax
    - sphinx_exercise
    - sphinx-mathjax-offline
  config:
    # plotly.js is served once from _static (copied there by _ext/relcourse_book.py) and
    # loaded by the pages that hold a plotly figure; the figures carry no copy of it.
    # Set true to list it in html_js_files, i.e. load it on every page.
    relcourse_plotly_js_everywhere: false
    # Every exercise solution is a collapsed dropdown (the notebooks' solution-start
    # cells carry no :class: dropdown; see tools/format_notebooks.py).
    relcourse_fold_solutions: true
    # The plotly mimetype bundle is for JupyterLab; the book uses the text/html one.
    suppress_warnings: [mystnb.unknown_mime_type, myst.domains]
    nb_execution_raise_on_error: true
    nb_merge_streams: true
    nb_execution_show_tb: true
    autosummary_generate: true
    autodoc_default_options:
      members: true
      undoc-members: true
    autodoc_typehints: none
    autodoc_member_order: bysource
    napoleon_google_docstring: false
    napoleon_numpy_docstring: true
    # Types stay text ("array_like, shape (..., 3)"), not cross-references.
    napoleon_use_param: false
    napoleon_use_rtype: false
    napoleon_use_ivar: true
    # Offline build: no intersphinx inventories, so references to numpy, plotly, builtins
    # and plain-text types cannot resolve. References into relcourse itself must.
    nitpick_ignore_regex:
      - ["py:.*", "(?!relcourse\\.).*"]
    nb_render_markdown_format: myst
    # The book has no live widgets (each explorer shows its static figure there), so load
    # no widget manager (myst-nb would fetch require.js and one from a CDN).
    nb_ipywidgets_js: {}
    add_module_names: false
    html_show_copyright: true
    # pydata-sphinx-theme logs a console error when no default colour mode is set.
    html_context:
      default_mode: light
    html_theme_options:
      search_bar_text: Search the course...
      use_download_button: false
      use_fullscreen_button: true
      navigation_with_keys: false
    intersphinx_mapping: {}
    bibtex_reference_style: author_year
    bibtex_default_style: plain
