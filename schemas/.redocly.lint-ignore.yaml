# Problems redocly lint is told to accept, each with why.
openapi.yaml:
  operation-2xx-response:
    # GET / is a redirect to the viewer: 302 is its only answer.
    - '#/paths/~1/get/responses'
