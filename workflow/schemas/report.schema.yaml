$schema: "https://json-schema.org/draft/2020-12/schema"
description: section 'report' of the config (scorecard and report)
type: object
additionalProperties: false
required: [scorecard_campaign]
properties:
  scorecard_campaign:
    type: string
    description: the campaign whose outputs the reproduction scorecard compares with paper A
