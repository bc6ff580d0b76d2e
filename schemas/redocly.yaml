# Redocly CLI settings for `redocly lint openapi.yaml` (scripts/lint-openapi.sh, a CI stage). recommended-strict:
# the recommended rules with every warning an error, so any problem fails the lint.
extends:
  - recommended-strict
rules:
  # The probes, listings and metrics have no client error of their own (408/431/503 of the transport apply to
  # every route and are described once, in info.description).
  operation-4xx-response: off
  # The project has not chosen a licence yet.
  info-license: off
