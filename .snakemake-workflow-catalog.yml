usage:
  mandatory-flags:
    desc: >-
      Install the package first (`pip install -e .` in a fresh virtual environment); the rules
      run its `wrinkle` command. The paper scene is the default config; `--configfile
      config/scenes/quick.yaml` is the quick scene. See config/README.md.
    flags: "-c2"
  software-stack-deployment:
    conda: false
    apptainer: false
    apptainer+conda: false
  report: true
