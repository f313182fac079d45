# preprocess stage rules (see common.smk for paths and input functions)
