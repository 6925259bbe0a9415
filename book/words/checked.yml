# The appendix's variable sentences (book/checked.md), glued by liqdem.studies.words.glue_words; the values
# come from liqdem.studies.reference_tables.

files:
  dirty_list: {each: dirty, item: "{name}", join: ", ", empty: ""}
  dirty_files:
    case: n_dirty
    0: Every file was made from a committed tree, and so were the runs each names.
    1: >-
      One file was made from a checkout with uncommitted changes, or from runs that were, before the campaign
      runner refused such a tree: {dirty_list}; its numbers are not yet tied to a commit (rerun from a clean
      clone, it replaces the file).
    otherwise: >-
      {n_dirty} files were made from a checkout with uncommitted changes, or from runs that were, before the
      campaign runner refused such a tree: {dirty_list}; their numbers are not yet tied to a commit (each is
      rerun from a clean clone and replaces the file).
