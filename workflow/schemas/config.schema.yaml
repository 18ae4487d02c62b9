$schema: "http://json-schema.org/draft-07/schema#"
description: >
  Configuration of the edbd workflow (config/config.yaml). A run's edbd parameters are the
  `defaults`, then its study's `parameters`, then its point's values; any key that
  `edbd-init --print-config` lists may be used ("section.key": value) and the programs validate the
  values themselves.
type: object
required: [programs, ensemble, seed, segments, defaults, studies]
additionalProperties: false
definitions:
  edbd_parameters:
    type: object
    description: edbd parameters, "section.key" -> value (number, string or .inf)
    propertyNames:
      pattern: "^(system|init|dynamics|equilibrate|produce|analyse|run)\\.[A-Za-z_0-9]+$"
    additionalProperties:
      type: [number, string]
properties:
  programs:
    type: string
    description: folder of the edbd-* programs (scripts/build.sh builds them into build/src/tools)
  ensemble:
    type: integer
    minimum: 1
    description: independent systems (seeds seed, seed+1, ...) per state point
  seed:
    type: integer
    minimum: 0
    description: base random seed; system s of every state point uses seed + s
  segments:
    type: integer
    minimum: 1
    description: production jobs per run; each resumes from the checkpoint of the one before (batch wall-time limits)
  results:
    type: string
    default: results
    description: folder of every output (states, runs, analyses, figures, logs)
  reference:
    type: string
    default: analysis/reference
    description: folder of the reference data files overlaid on the figures (schema in its SCHEMA.md)
  defaults:
    $ref: "#/definitions/edbd_parameters"
  studies:
    type: object
    description: study name -> its state points; the figures select studies by these names
    propertyNames:
      pattern: "^[a-z][a-z0-9_]*$"
      not: {enum: [states, figures, theory, logs, checks]}
    additionalProperties:
      type: object
      additionalProperties: false
      properties:
        description: {type: string, description: free text for the reader of the config}
        ensemble: {type: integer, minimum: 1, description: overrides the global ensemble size}
        parameters:
          $ref: "#/definitions/edbd_parameters"
        vary:
          type: object
          description: "parameter -> list of values; the points are all combinations"
          propertyNames:
            pattern: "^(system|init|dynamics|equilibrate|produce|analyse|run)\\.[A-Za-z_0-9]+$"
          additionalProperties:
            type: array
            minItems: 1
            items: {type: [number, string]}
        points:
          type: array
          description: explicit points (each a set of parameters), instead of or besides vary
          items:
            $ref: "#/definitions/edbd_parameters"
