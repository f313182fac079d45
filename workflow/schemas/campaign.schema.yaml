$schema: "https://json-schema.org/draft/2020-12/schema"
description: one campaign, either virtual-rig (synthetic) or a directory of rig files
type: object
required: [source]
oneOf:
  - properties:
      source: {const: files}
      path: {type: string, minLength: 1, description: directory read recursively for *.nc}
    required: [source, path]
    additionalProperties: false
  - properties:
      source: {const: synthetic}
      seed: {type: integer, minimum: 0}
      temperatures:
        type: array
        minItems: 1
        items:
          type: object
          required: [ambient]
          properties:
            ambient: {type: number, minimum: -60, maximum: 60}
      stops:
        type: object
        required: [runs, speed, normal_force]
        properties:
          runs: {type: integer, minimum: 0}
          speed: {type: number, exclusiveMinimum: 0}
          normal_force: {type: number, exclusiveMinimum: 0}
      drags:
        type: object
        required: [runs, speeds, duration, normal_force]
        properties:
          runs: {type: integer, minimum: 0}
          speeds: {type: array, items: {type: number, exclusiveMinimum: 0}}
          duration: {type: number, exclusiveMinimum: 0}
          normal_force: {type: number, exclusiveMinimum: 0}
    required: [source, seed, temperatures, stops, drags]
