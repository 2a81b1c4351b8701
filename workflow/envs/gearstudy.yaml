# For `snakemake --use-conda`: Python 3.11 and the gearstudy package (installed from this checkout).
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - --editable ../..
