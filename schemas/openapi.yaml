openapi: 3.1.0
info:
  title: followahead planning service (fa-server)
  version: 0.1.0
  summary: Plans a robot's goal 1-2 m ahead of a walking person, clear of obstacles and in sight of them.
  description: |
    A robot walks ahead of a person. POST the robot pose, the person's recent poses and a map id; get a goal
    and the search tree. The default method, lead, searches navigation goals, each valued by the drive the
    robot's own navigation stack would make to it against a map-aware prediction of the person; mcts_drl is
    the IROS 2023 paper's Monte Carlo search over robot moves valued by a Q-network. Units: metres, radians counter-clockwise, seconds, map frame (REP-103).
    The JSON Schemas next to this file are the contract; the server embeds and enforces them.

    Every answer carries X-Request-ID (the caller's, echoed, or a new one). Every 4xx/5xx answer is
    application/problem+json (problem.schema.json); each entry of its `errors` has an RFC 6901 `pointer` into
    the request body and a `detail`. No input yields a 500.

    Any request can also be answered, before it reaches its route:
    - 408 when its headers or body do not arrive within the read deadline (server/README.md: 10 s for the
      headers; for the body 10 s plus 1 s per 16 KiB); the connection is closed;
    - 431 when its headers exceed 8 KiB, 400 when it is not HTTP/1.x;
    - 503 with Retry-After when the server holds --max-connections connections and none of them is idle;
      the connection is closed.

    Writes (PUT and DELETE on /v1/maps/{id}) need the server's write token as `Authorization: Bearer <token>`
    (fa-server --write-token-file); a server started without one refuses writes with 403 unless it was started
    with --allow-anonymous-writes. Plans and reads need no credential.
servers:
  - url: http://127.0.0.1:8080
security: []
tags:
  - name: plans
    description: planning, as JSON or as a picture
  - name: maps
    description: the map folder and its cache
  - name: operations
    description: probes, metrics, version
  - name: viewer
    description: the debug page
components:
  securitySchemes:
    writeToken:
      type: http
      scheme: bearer
      description: the token in the file given to fa-server --write-token-file (FA_WRITE_TOKEN_FILE)
  parameters:
    MapId:
      name: id
      in: path
      required: true
      schema:
        $ref: 'common.schema.json#/definitions/mapId'
    RequestId:
      name: X-Request-ID
      in: header
      required: false
      description: echoed when 1..128 printable ASCII characters, else replaced by a new id
      schema:
        type: string
  headers:
    RequestId:
      description: the request's id, also in the problem body and the access log line
      schema:
        type: string
  responses:
    Problem:
      description: RFC 9457 problem details
      headers:
        X-Request-ID:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: 'problem.schema.json'
    Unauthorized:
      description: no Authorization header, or a token that is not the server's write token
      headers:
        WWW-Authenticate:
          description: 'Bearer realm="fa-server" (with error="invalid_token" for a wrong token)'
          schema:
            type: string
        X-Request-ID:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: 'problem.schema.json'
    Forbidden:
      description: the server takes no map writes (started without --write-token-file or --allow-anonymous-writes)
      headers:
        X-Request-ID:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: 'problem.schema.json'
    Overloaded:
      description: every planner is busy and the bounded queue (--queue) is full, or the server is shutting down
      headers:
        Retry-After:
          description: seconds
          schema:
            type: integer
        X-Request-ID:
          $ref: '#/components/headers/RequestId'
      content:
        application/problem+json:
          schema:
            $ref: 'problem.schema.json'
    MapInfo:
      description: the map
      headers:
        X-Request-ID:
          $ref: '#/components/headers/RequestId'
      content:
        application/json:
          schema:
            $ref: 'map-info.schema.json'
paths:
  /v1/plan:
    post:
      operationId: plan
      tags: [plans]
      summary: Plan the robot's next goal ahead of the person
      parameters:
        - $ref: '#/components/parameters/RequestId'
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: 'plan-request.schema.json'
            examples:
              free_space:
                externalValue: '../examples/requests/plan_free_space.json'
              house:
                externalValue: '../examples/requests/plan_house.json'
              people:
                externalValue: '../examples/requests/plan_people.json'
      responses:
        '200':
          description: planned (status ok) or no collision-free move exists (status no_goal, goal null)
          headers:
            X-Request-ID:
              $ref: '#/components/headers/RequestId'
            Server-Timing:
              description: 'milliseconds spent in the handler: wait (queue), decode (parse, schema, checks, map lookup), plan, write'
              schema:
                type: string
                examples:
                  - 'wait;dur=0.012, decode;dur=0.101, plan;dur=0.580, write;dur=0.197'
          content:
            application/json:
              schema:
                $ref: 'plan-response.schema.json'
        '400':
          $ref: '#/components/responses/Problem'
          description: malformed JSON or schema violation
        '404':
          $ref: '#/components/responses/Problem'
        '408':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Overloaded'
  /v1/plan/render:
    post:
      operationId: renderPlan
      tags: [plans]
      summary: The same plan drawn as a PNG (the paper's Fig. 1, with legend and scale bar), for curl and bug reports
      description: |
        Same body, parsing, validation, map cache and errors as POST /v1/plan; the answer is the picture instead
        of the JSON. A map picture keeps the map's aspect ratio (the grid's own frame, north up when the origin's
        yaw is 0); a free-space plan gets a white canvas around everything drawn. Tree edges: ok shaded by value,
        collision red, occluded blue; the predicted person path magenta; the goal a green (0, 200, 0) star.
      parameters:
        - $ref: '#/components/parameters/RequestId'
        - name: max_size
          in: query
          description: pixels of the longer side at most
          schema:
            type: integer
            minimum: 64
            maximum: 4096
            default: 1400
        - name: min_size
          in: query
          description: pixels of the longer side at least
          schema:
            type: integer
            minimum: 16
            maximum: 4096
            default: 700
        - name: legend
          in: query
          schema:
            enum: ['0', '1', 'true', 'false']
            default: '1'
        - name: scale_bar
          in: query
          schema:
            enum: ['0', '1', 'true', 'false']
            default: '1'
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: 'plan-request.schema.json'
      responses:
        '200':
          description: the picture (also for status no_goal, then without a goal star)
          headers:
            X-Request-ID:
              $ref: '#/components/headers/RequestId'
            X-Plan-Status:
              description: 'ok | no_goal'
              schema:
                type: string
            X-Plan-Ms:
              description: planning time, milliseconds
              schema:
                type: number
          content:
            image/png:
              schema:
                type: string
                contentMediaType: image/png
        '400':
          $ref: '#/components/responses/Problem'
          description: malformed JSON, schema violation or bad query parameter
        '404':
          $ref: '#/components/responses/Problem'
        '408':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
        '503':
          $ref: '#/components/responses/Overloaded'
  /v1/maps:
    get:
      operationId: listMaps
      tags: [maps]
      summary: Every map in the map folder, loaded or not
      responses:
        '200':
          description: the maps
          content:
            application/json:
              schema:
                $ref: 'map-list.schema.json'
  /v1/maps/{id}:
    parameters:
      - $ref: '#/components/parameters/MapId'
    get:
      operationId: getMap
      tags: [maps]
      summary: One map (loads it into the cache)
      responses:
        '200':
          $ref: '#/components/responses/MapInfo'
        '400':
          $ref: '#/components/responses/Problem'
        '404':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
    put:
      operationId: putMap
      tags: [maps]
      summary: Create or replace a map; the answer comes once the new map is durable on disk
      description: |
        One atomic commit: after a crash or power loss the folder holds the new map or the old one (with its
        version), never a mix. The body is checked by building the map before anything is written.
      security:
        - writeToken: []
      parameters:
        - name: format
          in: query
          description: 'bt: the body is an OctoMap .bt stream'
          schema:
            enum: [bt]
        - name: resolution
          in: query
          description: image bodies only, metres per pixel (required for them)
          schema:
            type: number
        - name: origin_x
          in: query
          schema:
            type: number
            default: 0
        - name: origin_y
          in: query
          schema:
            type: number
            default: 0
        - name: origin_theta
          in: query
          schema:
            type: number
            default: 0
        - name: negate
          in: query
          schema:
            type: integer
            enum: [0, 1]
            default: 0
        - name: occupied_thresh
          in: query
          schema:
            type: number
            default: 0.65
        - name: free_thresh
          in: query
          schema:
            type: number
            default: 0.196
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: 'map-upload.schema.json'
          image/png:
            schema:
              type: string
              contentMediaType: image/png
          image/x-portable-graymap:
            schema:
              type: string
              contentMediaType: image/x-portable-graymap
          application/octet-stream:
            schema:
              type: string
              contentMediaType: application/octet-stream
      responses:
        '200':
          $ref: '#/components/responses/MapInfo'
        '201':
          $ref: '#/components/responses/MapInfo'
        '400':
          $ref: '#/components/responses/Problem'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '408':
          $ref: '#/components/responses/Problem'
        '413':
          $ref: '#/components/responses/Problem'
        '415':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
          description: "not a usable map: undecodable, an image larger than the server's --max-map-pixels (checked from its header), an OctoMap whose 2D slice would exceed 2^24 cells; the stored map is kept"
    delete:
      operationId: deleteMap
      tags: [maps]
      summary: Remove the map's files (its version counter is kept)
      security:
        - writeToken: []
      responses:
        '204':
          description: removed
        '400':
          $ref: '#/components/responses/Problem'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '404':
          $ref: '#/components/responses/Problem'
  /v1/maps/{id}/image:
    parameters:
      - $ref: '#/components/parameters/MapId'
    get:
      operationId: getMapImage
      tags: [maps, viewer]
      summary: The map's grid as a PNG, one pixel per cell (an OctoMap's 2D collision slice), for the viewer
      description: 8-bit grey, top row = highest y; free 254, occupied 0, unknown 205 (map_server's trinary values).
      responses:
        '200':
          description: the grid
          headers:
            X-Map-Resolution:
              description: metres per cell
              schema:
                type: number
            X-Map-Origin-X:
              description: map-frame x of the lower-left corner of cell (0, 0), in metres
              schema:
                type: number
            X-Map-Origin-Y:
              description: map-frame y of that corner, in metres
              schema:
                type: number
            X-Map-Origin-Theta:
              description: yaw of the grid in the map frame, in radians
              schema:
                type: number
            X-Map-Version:
              description: the map's version
              schema:
                type: integer
          content:
            image/png:
              schema:
                type: string
                contentMediaType: image/png
        '400':
          $ref: '#/components/responses/Problem'
        '404':
          $ref: '#/components/responses/Problem'
        '405':
          $ref: '#/components/responses/Problem'
        '422':
          $ref: '#/components/responses/Problem'
  /v1/info:
    get:
      operationId: getInfo
      tags: [operations]
      summary: Version, weights SHA-256 and architecture, planner defaults, limits
      responses:
        '200':
          description: info
          content:
            application/json:
              schema:
                $ref: 'info.schema.json'
  /livez:
    get:
      operationId: livez
      tags: [operations]
      summary: Alive (also /healthz)
      responses:
        '200':
          description: 'alive: {"status":"alive"}'
  /healthz:
    get:
      operationId: healthz
      tags: [operations]
      summary: Alias of /livez
      responses:
        '200':
          description: alive
  /readyz:
    get:
      operationId: readyz
      tags: [operations]
      summary: Ready (weights loaded, listening); 503 while shutting down
      responses:
        '200':
          description: 'ready: {"status":"ready"}'
        '503':
          $ref: '#/components/responses/Problem'
  /metrics:
    get:
      operationId: metrics
      tags: [operations]
      summary: Prometheus text format, names prefixed followahead_, base units
      responses:
        '200':
          description: metrics
          content:
            text/plain:
              schema:
                type: string
  /:
    get:
      operationId: viewerRedirect
      tags: [viewer]
      summary: Redirects to the debug viewer (/viewer/)
      responses:
        '302':
          description: 'Location: /viewer/'
  /viewer/{file}:
    parameters:
      - name: file
        in: path
        required: true
        description: 'empty (index.html), viewer.js or viewer.css'
        schema:
          type: string
    get:
      operationId: viewerFile
      tags: [viewer]
      summary: The debug viewer page (server/viewer/, embedded in the binary)
      responses:
        '200':
          description: the file
          content:
            text/html:
              schema:
                type: string
            text/javascript:
              schema:
                type: string
            text/css:
              schema:
                type: string
        '404':
          $ref: '#/components/responses/Problem'
