$schema: "https://json-schema.org/draft/2020-12/schema"
description: section 'diagnose' of the config (placeholder, to be specified by its stage)
type: object
