$schema: "https://json-schema.org/draft/2020-12/schema"
description: section 'preprocess' of the config (placeholder, to be specified by its stage)
type: object
