# The repository's workflow (paper scene by default; README "Quick start"):
#   snakemake -c2                                        # every figure and table of the paper
#   snakemake -c2 --configfile config/scenes/quick.yaml  # the quick scene
# The rules live in workflow/ (the Snakemake workflow catalog's layout); an included file's
# default target does not carry over, so this file names it.


include: "workflow/Snakefile"


rule default:
    default_target: True
    input:
        rules.all.input,
