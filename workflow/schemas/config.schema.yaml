$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  brakefiv workflow configuration (config/config.yaml). Every section has its own
  schema file beside this one; unknown keys are rejected everywhere.
type: object
additionalProperties: false
required: [campaigns, preprocess, identify, calibrate, simulate, paperB, diagnose, report]
properties:
  campaigns:
    description: named campaigns, the unit of input data (results/<campaign>/...)
    type: object
    minProperties: 1
    # names of the pipeline's own results directories (plausible, paperB, logs) are refused by
    # brakefiv.campaigns.check_campaigns, derived from brakefiv.paths
    propertyNames:
      pattern: "^[A-Za-z][A-Za-z0-9_-]*$"
    additionalProperties:
      $ref: campaign.schema.yaml
  preprocess:
    $ref: preprocess.schema.yaml
  identify:
    $ref: identify.schema.yaml
  calibrate:
    $ref: calibrate.schema.yaml
  simulate:
    $ref: simulate.schema.yaml
  paperB:
    $ref: paperb.schema.yaml
  diagnose:
    $ref: diagnose.schema.yaml
  report:
    $ref: report.schema.yaml
