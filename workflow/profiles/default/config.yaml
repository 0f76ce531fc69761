# Local profile: snakemake --profile workflow/profiles/default
cores: 2
printshellcmds: true
rerun-incomplete: true
keep-going: false
