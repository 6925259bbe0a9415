# Table of contents (jupyter-book 1.x, sphinx-external-toc format).
format: jb-book
root: intro
# Chapters to come, in this order (each a MyST markdown notebook in book/):
# chapters:
#   - file: model           # the DEM model: contact law, integration, units
#   - file: preparation     # specimen generation and isotropic consolidation
#   - file: undrained       # monotonic undrained (constant-volume) triaxial tests
#   - file: cyclic          # cyclic undrained tests and the onset of liquefaction
#   - file: micromechanics  # coordination number, fabric, contact forces
#   - file: status          # what is reproduced, what is not, and open issues
#   - file: data            # the NetCDF outputs and their schema
