openapi: 3.0.3
info:
  title: Bionic Swarm gateway HTTP API
  version: '1'
  description: >-
    The HTTP API of the gateway (`bionic gateway`, started by `bionic up`): the only part
    phones and the laptop dashboard talk to. Written from the code (gateway/http_api.cpp,
    session_routes.cpp, agent_routes.cpp, map_routes.cpp, event_routes.cpp and the checks they
    call); docs/api.md is the prose description.


    **Listeners.** The same routes serve two listeners: HTTPS on every interface (default port
    8443, a self-signed certificate made at first start) for the phones, and plain HTTP on
    127.0.0.1 only (default port 8080) for the laptop's own dashboard and tools. Both are built
    on cpp-httplib 0.11.4; every GET route also answers HEAD (httplib dispatches HEAD to the GET
    handlers).


    **Bodies.** API messages are the protobuf messages of `idl/api/v1/bionic_api.proto`
    (package `bionic.api.v1`) in the proto3 JSON mapping; every schema below that is named
    after a proto message has that message's fields. Answers are written by `ToApiJson`
    (gateway/api_views.cpp): `google::protobuf::util::MessageToJsonString` with
    `JsonPrintOptions.always_print_primitive_fields = true` (all other options at their
    defaults: lowerCamelCase field names, no whitespace). So in every answer each scalar and
    each repeated field is present even at its default (`0`, `""`, `false`, `[]`), while a
    message-typed field that is not set and a proto3 `optional` field that is not set
    (`Fix.headingDeg`, the `Sensor` channels) are left out. 64-bit integers (`int64`,
    `uint64`) are printed as decimal strings, 32-bit ones as JSON numbers, doubles as JSON
    numbers (a non-finite double would be the string `"NaN"`, `"Infinity"` or `"-Infinity"`).
    Answers are sent as `Content-Type: application/json`.


    Request bodies are read by `ParseBody` (gateway/http_api.h) and `FromApiJson`: the body
    must be non-empty and sent as `Content-Type: application/json` (parameters such as
    `; charset=utf-8` are allowed); it is scanned first (gateway/json_check.cpp) and refused
    with 400 when it is not valid JSON, nests deeper than 16 objects/arrays, or names a key
    twice in one object (the proto name `reading_id` and the JSON name `readingId`, and
    spellings that differ only by escapes, count as one key); each field an operation requires
    must be present and not `null`. It is then parsed by
    `google::protobuf::util::JsonStringToMessage` with `ignore_unknown_fields = false`: an
    unknown field or a value of the wrong type is 400 (`the body is not a valid <Message>: …`).
    The parser takes lowerCamelCase names or the proto field names, and 64-bit integers as
    strings or numbers.


    **Errors.** Every 4xx and 5xx answer with a body is an `Error` (`{"error": "<one
    sentence>"}`, application/json), written by `SendError`; the status comes from one mapping,
    `HttpStatusFor`: the refusals tagged in gateway/refusals.h (session ended 410, state in the
    way 409, body too large 413, head too large 431, URL too long 414, length required 411,
    range not satisfiable 416), then by Status code: InvalidArgument 400, Unauthenticated 401,
    PermissionDenied 403, NotFound 404, AlreadyExists 409, OutOfRange and FailedPrecondition
    422, ResourceExhausted 429, Unavailable and DeadlineExceeded 503, anything else 500. Every
    429 carries `Retry-After` (`1` unless the refusal set its own).


    **Guards shared by every route** (they apply to each operation below and are listed in
    each): before routing (`BeforeRouting`, gateway/http_api.cpp) — more than 100 header lines
    is 431; a `Content-Length` over 16384 bytes is 413, answered before the body is read, for
    any method; a `Transfer-Encoding` header is 411; the connection is closed after these
    three. Then, for a client address other than 127.0.0.1, more than 50 requests a second
    (burst 200) is 429 with `Retry-After: 1`, and an address whose failed authentications
    (answers 401 or 403; 0.5 a second, burst 20) are used up is 429 with `Retry-After: 10`.
    For paths under `/api/` only: on the loopback listener a `Host` other than `127.0.0.1`,
    `localhost` or `[::1]` (any port) is 403, and on both listeners a request a browser marks
    as coming from another page (`Sec-Fetch-Site` other than `same-origin` or `none`, or an
    `Origin` other than the listener's own `scheme://Host`) is 403. For paths outside `/api/`
    and `/healthz`, more than one range (`Range: bytes=0-9,20-29`, or two `Range` headers) is
    416; the API and `/healthz` ignore `Range` and answer whole. httplib's own refusals go
    through the error handler: a malformed request head is 400, a head past the connection's
    64 KiB bound is 431 (connection closed), a body past 16 KiB is 413, a URL over 8 KiB is 414,
    a path no route matches (or a method no route has) is 404 `no such endpoint`. An exception
    in a handler is 500. On the plain-HTTP listener a connection over the listener's cap (1024
    connections with the HTTPS listener off, 256 when it is on) or over 64 from one address
    other than 127.0.0.1 is answered 503 with `Retry-After: 5` and `Connection: close` before
    httplib reads it; on the HTTPS listener such a connection is closed without an answer.


    **Security headers.** Every answer carries `Content-Security-Policy`,
    `X-Content-Type-Options: nosniff`, `X-Frame-Options: DENY`, `Referrer-Policy: no-referrer`,
    `Cross-Origin-Opener-Policy: same-origin`, `Cross-Origin-Resource-Policy: same-origin`,
    and on HTTPS `Strict-Transport-Security: max-age=31536000` (see components/headers).


    **Credentials** (components/securitySchemes): a token is taken from `Authorization:
    Bearer <token>` (the header must start with exactly `Bearer `) or, only when that header
    does not carry one and only on GET (not HEAD), from the `token` query parameter. The laptop
    key counts
    only on the loopback listener (plain HTTP from 127.0.0.1 or ::1); the admin token counts on
    both. A session's join or agent token says who is calling, on the loopback listener too.
    Only the admin (laptop key or admin token) learns that a session id does not exist (404);
    anyone else is answered 401 or 403 as for a session that exists. For an archived session
    (ended and moved out of memory) only its join token and the admin are recognised: any other
    request naming it, including one with no token, is 410.
servers:
  - url: https://{host}:{port}
    description: >-
      The phones' HTTPS listener, on every interface (self-signed certificate). The join links
      name the laptop by its first LAN address, or by `--public-host`.
    variables:
      host:
        default: 192.168.43.10
        description: the laptop's address on the field network
      port:
        default: '8443'
  - url: http://127.0.0.1:{port}
    description: The laptop's own listener, plain HTTP on 127.0.0.1 only.
    variables:
      port:
        default: '8080'
tags:
  - name: health
    description: The gateway's health and limits.
  - name: sessions
    description: Creating, listing, reading, ending and deleting sessions.
  - name: agents
    description: Joining a session, the people in it, their positions and goals.
  - name: readings
    description: Posting and listing readings.
  - name: maps
    description: The kriged map of a session.
  - name: exports
    description: A session's readings and map as files.
  - name: events
    description: Server-Sent Events of a session.
  - name: pages
    description: The web app's static files.

paths:
  /healthz:
    get:
      tags: [health]
      operationId: getHealth
      summary: The gateway's health, its limits and their use
      description: >-
        Always 200 when answered, also when `status` is `degraded` (with `problems` listed):
        no kriging, planner or recorder service heard from on DDS in the last 5 s, a bound of
        `limits` reached, the journal not writable, republishing after a restart failed, a
        recorder that cannot write its store, a kriging service holding more than the budget,
        readings from DDS dropped. `limits` holds `sessions`, `agents`, `readings`,
        `readingsInOneSession`, `krigingMemoryMb`, `eventStreams` and the listeners'
        connections (`connections`, or `connectionsHttps` and `connectionsLoopback`). Not under
        `/api/`, so the Host and origin checks do not apply.
      x-bionic-pattern: '/healthz'
      security: []
      responses:
        '200':
          description: The health report.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Health'
        '400':
          $ref: '#/components/responses/MalformedRequest'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          $ref: '#/components/responses/ConnectionsFull'

  /api/v1/strategies:
    get:
      tags: [sessions]
      operationId: listStrategies
      summary: What a session can be planned by
      description: >-
        Every registered strategy in the registry's order, and the default. The same for
        everyone, so no credential is needed (the shared guards still apply).
      x-bionic-pattern: '/api/v1/strategies'
      security: []
      responses:
        '200':
          description: The strategies.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/StrategyList'
        '400':
          $ref: '#/components/responses/MalformedRequest'
        '403':
          $ref: '#/components/responses/ForeignOrigin'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          $ref: '#/components/responses/ConnectionsFull'

  /api/v1/sessions:
    post:
      tags: [sessions]
      operationId: createSession
      summary: Create a session (laptop key or admin token)
      description: >-
        Either a fixed `grid` (origin = south-west corner of cell (0, 0)), or
        `centreOnFirstAgent: true` with `cellSizeM`, `widthCells` and `heightCells` (the first
        agent's first fix within `maxGpsAccuracyM` becomes the grid's centre), or a field shape
        in `fieldGeojson` (with `cellSizeM` or `grid.cellSizeM`), which replaces both. No field
        is required by the JSON check; the rules are those of `CheckSessionRequest`
        (gateway/session_rules.cpp). The SessionConfig is published on DDS (a failure to
        publish is logged, not answered).
      x-bionic-pattern: '/api/v1/sessions'
      security:
        - laptopKey: []
        - adminToken: []
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/CreateSessionRequest'
      responses:
        '201':
          description: Created. The session as the admin sees it (with `joinUrl`), its join URL
            and join token.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/CreateSessionResponse'
        '400':
          description: >-
            Not `Content-Type: application/json`; an empty body; malformed JSON, a key given
            twice, an unknown field or a mistyped value; a rule of the request broken (name over
            64 characters or with control, invisible or text-direction characters; variable not
            1–32 of `A-Z a-z 0-9 . _ : -`; unit over 16 characters; `valueMin` not below
            `valueMax`; unknown strategy or variogram model; a bad `start` rule, or
            `startTeamSize` over 256 with a start rule; `maxGpsAccuracyM` outside (0, 1000];
            weights the planner refuses; neither a grid nor `centreOnFirstAgent`; cell size
            outside 0.5–1000 m; a side outside 2–1000 cells; more than 250000 cells; an origin
            that is not a WGS84 position; an obstacle outside the grid; obstacles covering the
            whole grid); an unreadable or invalid field shape (`fieldGeojson`); a grid whose
            kriging alone needs more than the whole memory budget; or a malformed request head.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          description: >-
            A join or agent token (of any session) instead of the laptop key or admin token; or
            the shared API guard (a page of another origin, or a loopback request whose Host is
            not the laptop).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          description: >-
            The gateway runs the most active sessions it can (64); the kriging memory budget is
            committed to the sessions it keeps (the message gives the figures); or the shared
            per-address limits (requests, failed logins).
          headers:
            Retry-After:
              $ref: '#/components/headers/RetryAfter'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          description: >-
            The session could not be stored (`cannot store the session: …`); or the listener's
            connections are all taken (plain HTTP, with `Retry-After: 5`).
          headers:
            Retry-After:
              $ref: '#/components/headers/RetryAfter'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
    get:
      tags: [sessions]
      operationId: listSessions
      summary: Every session the gateway keeps, newest first (laptop key or admin token)
      description: >-
        The running sessions and every ended one the gateway keeps, archived ones included
        (those list no `obstacles`), sorted by `createdUnixMs`, newest first. Resident sessions
        are shown as the admin sees them (with `joinUrl`); archived ones without it.
      x-bionic-pattern: '/api/v1/sessions'
      security:
        - laptopKey: []
        - laptopKeyQuery: []
        - adminToken: []
        - adminTokenQuery: []
      responses:
        '200':
          description: The sessions.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SessionList'
        '400':
          $ref: '#/components/responses/MalformedRequest'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          description: >-
            A join or agent token (of any session) instead of the laptop key or admin token; or
            the shared API guard.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          $ref: '#/components/responses/ConnectionsFull'

  /api/v1/sessions/{sessionId}:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    get:
      tags: [sessions]
      operationId: getSession
      summary: One session (join, agent or admin)
      description: >-
        `joinUrl` is filled in only for the admin (laptop key or admin token) and is `""`
        otherwise; an archived session is answered from its archived summary (no `obstacles`,
        no `joinUrl`). `gridDefined` is false until a centred session has its first good fix.
      x-bionic-pattern: '/api/v1/sessions/([^/]+)'
      security:
        - joinToken: []
        - joinTokenQuery: []
        - agentToken: []
        - agentTokenQuery: []
        - adminToken: []
        - adminTokenQuery: []
        - laptopKey: []
        - laptopKeyQuery: []
      responses:
        '200':
          description: The session.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Session'
        '400':
          $ref: '#/components/responses/MalformedRequest'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/OtherSession'
        '404':
          description: No such session (told only to the laptop key or the admin token).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          $ref: '#/components/responses/ArchivedSession'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          $ref: '#/components/responses/ConnectionsFull'
    delete:
      tags: [sessions]
      operationId: deleteSession
      summary: Delete an ended session for good (laptop key or admin token)
      description: >-
        Removes an ended (or archived) session from the gateway: its row, people, journal and
        stored map, and its instances on DDS if it is still resident. The caller repeats the id
        in `confirm`. Checked in this order: credentials, a running session (409), no such
        session, `confirm`, readings the recorder has not confirmed (503).
      x-bionic-pattern: '/api/v1/sessions/([^/]+)'
      security:
        - laptopKey: []
        - adminToken: []
      parameters:
        - name: confirm
          in: query
          required: true
          description: Must equal the session id (400 otherwise).
          schema:
            type: string
      responses:
        '200':
          description: Deleted.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/DeleteSessionResponse'
        '400':
          description: >-
            `confirm` missing or not the session id (`deleting a session is for good: send
            ?confirm=<id> to confirm it`); or a malformed request head.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/NotAdmin'
        '404':
          description: No such session (told only to the laptop key or the admin token).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '409':
          description: The session still runs (`end the session before deleting it`).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          $ref: '#/components/responses/ArchivedSession'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          description: >-
            Some of its readings have not reached the recorder yet (`N of its readings have not
            reached the recorder yet; try again once it runs`), the journal cannot be read, or
            the store cannot delete it; or the listener's connections are all taken (plain
            HTTP, with `Retry-After: 5`).
          headers:
            Retry-After:
              $ref: '#/components/headers/RetryAfter'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'

  /api/v1/sessions/{sessionId}/qr.svg:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    get:
      tags: [sessions]
      operationId: getSessionQrSvg
      summary: The join URL as a QR code (join, agent or admin)
      x-bionic-pattern: '/api/v1/sessions/([^/]+)/qr\.svg'
      security:
        - joinToken: []
        - joinTokenQuery: []
        - agentToken: []
        - agentTokenQuery: []
        - adminToken: []
        - adminTokenQuery: []
        - laptopKey: []
        - laptopKeyQuery: []
      responses:
        '200':
          description: An SVG picture of the join URL (libqrencode, error correction M).
          content:
            image/svg+xml:
              schema:
                type: string
        '400':
          description: >-
            The join URL cannot be encoded as a QR code; or a malformed request head.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/OtherSession'
        '404':
          description: No such session (told only to the laptop key or the admin token).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          description: >-
            The session is archived: its join URL is no longer served (also to its join token
            and the admin).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          $ref: '#/components/responses/ConnectionsFull'

  /api/v1/sessions/{sessionId}/join-token:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    post:
      tags: [sessions]
      operationId: rotateJoinToken
      summary: Replace the session's join token (laptop key or admin token)
      description: >-
        The old join link stops working at once (401), and event streams opened with it end;
        phones that joined keep their agent tokens. The body is not read, but as for every
        admin POST the request must say `Content-Type: application/json` (the dashboard sends
        `{}`).
      x-bionic-pattern: '/api/v1/sessions/([^/]+)/join-token'
      security:
        - laptopKey: []
        - adminToken: []
      requestBody:
        required: false
        description: Not read; any JSON (such as `{}`) or none, sent as application/json.
        content:
          application/json:
            schema:
              type: object
      responses:
        '200':
          description: The session (as the admin sees it), its new join URL and join token.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/CreateSessionResponse'
        '400':
          $ref: '#/components/responses/AdminPostNotJson'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/NotAdmin'
        '404':
          description: No such session (told only to the laptop key or the admin token).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          description: >-
            The session is archived (for the admin too), or an archived session asked without
            its join token or the admin's credential.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          description: >-
            The new join token could not be stored; or the listener's connections are all taken
            (plain HTTP, with `Retry-After: 5`).
          headers:
            Retry-After:
              $ref: '#/components/headers/RetryAfter'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'

  /api/v1/sessions/{sessionId}/end:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    post:
      tags: [sessions]
      operationId: endSession
      summary: End a session (laptop key or admin token)
      description: >-
        Ends the session; ending it again (or an archived one) answers the same. From then on
        joins, positions and readings taken after the end are 410. The inactive SessionConfig
        is published on DDS (a failure is logged, not answered) and every stream hears a
        `session` event. The body is not read, but the request must say `Content-Type:
        application/json` (the dashboard sends `{}`).
      x-bionic-pattern: '/api/v1/sessions/([^/]+)/end'
      security:
        - laptopKey: []
        - adminToken: []
      requestBody:
        required: false
        description: Not read; any JSON (such as `{}`) or none, sent as application/json.
        content:
          application/json:
            schema:
              type: object
      responses:
        '200':
          description: The ended session (`active` false, `endedUnixMs` set).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/EndSessionResponse'
        '400':
          $ref: '#/components/responses/AdminPostNotJson'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/NotAdmin'
        '404':
          description: No such session (told only to the laptop key or the admin token).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          $ref: '#/components/responses/ArchivedSession'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          description: >-
            The end could not be stored (`cannot store the end: …`); or the listener's
            connections are all taken (plain HTTP, with `Retry-After: 5`).
          headers:
            Retry-After:
              $ref: '#/components/headers/RetryAfter'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'

  /api/v1/sessions/{sessionId}/export.csv:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    get:
      tags: [exports]
      operationId: exportReadingsCsv
      summary: The session's readings as CSV (join, agent or admin)
      description: >-
        The same table as `bionic export`, with the session's name, the person's name, the
        variable and its unit in every row; fields quoted per RFC 4180, and a text field
        starting with `=`, `+`, `-`, `@`, a tab or CR prefixed with `'`. Archived sessions are
        read from the store.
      x-bionic-pattern: '/api/v1/sessions/([^/]+)/export\.csv'
      security:
        - joinToken: []
        - joinTokenQuery: []
        - agentToken: []
        - agentTokenQuery: []
        - adminToken: []
        - adminTokenQuery: []
        - laptopKey: []
        - laptopKeyQuery: []
      responses:
        '200':
          description: The CSV file.
          headers:
            Content-Disposition:
              $ref: '#/components/headers/ContentDispositionCsv'
          content:
            text/csv; charset=utf-8:
              schema:
                type: string
        '400':
          $ref: '#/components/responses/MalformedRequest'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/OtherSession'
        '404':
          description: >-
            No such session (told only to the laptop key or the admin token; also an archived
            session whose row is gone from the store).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          $ref: '#/components/responses/ArchivedSession'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          $ref: '#/components/responses/StoreOrConnections'

  /api/v1/sessions/{sessionId}/export.geojson:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    get:
      tags: [exports]
      operationId: exportReadingsGeoJson
      summary: The session's readings as a GeoJSON FeatureCollection (join, agent or admin)
      description: >-
        RFC 7946 (`[longitude, latitude]` in WGS84, flat properties), the same as `bionic
        export`. Archived sessions are read from the store.
      x-bionic-pattern: '/api/v1/sessions/([^/]+)/export\.geojson'
      security:
        - joinToken: []
        - joinTokenQuery: []
        - agentToken: []
        - agentTokenQuery: []
        - adminToken: []
        - adminTokenQuery: []
        - laptopKey: []
        - laptopKeyQuery: []
      responses:
        '200':
          description: The GeoJSON file.
          headers:
            Content-Disposition:
              $ref: '#/components/headers/ContentDispositionGeoJson'
          content:
            application/geo+json:
              schema:
                type: object
                description: A GeoJSON FeatureCollection, one Point feature per reading.
        '400':
          $ref: '#/components/responses/MalformedRequest'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/OtherSession'
        '404':
          description: >-
            No such session (told only to the laptop key or the admin token; also an archived
            session whose row is gone from the store).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          $ref: '#/components/responses/ArchivedSession'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          $ref: '#/components/responses/StoreOrConnections'

  /api/v1/sessions/{sessionId}/export.gpkg:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    get:
      tags: [exports]
      operationId: exportReadingsGeoPackage
      summary: The session's readings as a GeoPackage (join, agent or admin)
      description: >-
        One point layer, `readings`, in the session's CRS (the same as the map's GeoTIFF), with
        the columns of the CSV export; written by GDAL's GPKG driver (gis::ReadingsGeoPackage).
        Archived sessions are read from the store. Checked in this order: credentials, the
        session, its readings, the field.
      x-bionic-pattern: '/api/v1/sessions/([^/]+)/export\.gpkg'
      security:
        - joinToken: []
        - joinTokenQuery: []
        - agentToken: []
        - agentTokenQuery: []
        - adminToken: []
        - adminTokenQuery: []
        - laptopKey: []
        - laptopKeyQuery: []
      responses:
        '200':
          description: The GeoPackage file.
          headers:
            Content-Disposition:
              $ref: '#/components/headers/ContentDispositionGpkg'
          content:
            application/geopackage+sqlite3:
              schema:
                type: string
                format: binary
        '400':
          $ref: '#/components/responses/MalformedRequest'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/OtherSession'
        '404':
          description: >-
            `the field is not placed yet` (the session has no grid, so no CRS); GDAL wrote no
            file; or no such session (told only to the laptop key or the admin token; also an
            archived session whose row is gone from the store).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          $ref: '#/components/responses/ArchivedSession'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          description: >-
            GDAL could not write the GeoPackage (or has no GPKG driver); or a handler exception.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '503':
          $ref: '#/components/responses/StoreOrConnections'

  /api/v1/sessions/{sessionId}/export.tif:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    get:
      tags: [exports]
      operationId: exportMapGeoTiff
      summary: The latest map as a GeoTIFF or COG (join, agent or admin)
      description: >-
        Written by GDAL (gis::MapGeoTiff): Float32, DEFLATE; band 1 the estimate, band 2 the
        kriging standard deviation, both in the variable's unit; obstacle cells and cells
        without a finite value NoData -9999; one pixel per cell, north up; in the session's
        CRS (gis/session_crs.h: an azimuthal equidistant projection on WGS84 centred on the
        grid's south-west corner). `layout=cog` writes it with GDAL's COG driver (tiled, cloud
        optimised). An ended session's map is read from the store. Checked in this order:
        credentials, `layout`, the session, the field, the map.
      x-bionic-pattern: '/api/v1/sessions/([^/]+)/export\.tif'
      security:
        - joinToken: []
        - joinTokenQuery: []
        - agentToken: []
        - agentTokenQuery: []
        - adminToken: []
        - adminTokenQuery: []
        - laptopKey: []
        - laptopKeyQuery: []
      parameters:
        - name: layout
          in: query
          required: false
          description: >-
            `plain` (or absent or empty): GDAL's GeoTIFF, band-interleaved, offered as
            `<base>_map.tif`; `cog`: a cloud-optimised GeoTIFF, offered as `<base>_map_cog.tif`.
            Anything else is 400.
          schema:
            type: string
            enum: ['', plain, cog]
            default: plain
      responses:
        '200':
          description: The GeoTIFF file.
          headers:
            Content-Disposition:
              $ref: '#/components/headers/ContentDispositionTif'
          content:
            image/tiff:
              schema:
                type: string
                format: binary
        '400':
          description: >-
            `layout must be plain or cog (got '…')`; or a malformed request head.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/OtherSession'
        '404':
          description: >-
            `the field is not placed yet` (a centred session before its first good fix),
            `no map yet`, GDAL wrote no file, or no such session (told only to the laptop key
            or the admin token).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          $ref: '#/components/responses/ArchivedSession'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '422':
          description: The map does not match the session's grid.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          description: >-
            GDAL could not write the GeoTIFF (or has no MEM, GTiff or COG driver); or a
            handler exception.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '503':
          $ref: '#/components/responses/StoreOrConnections'

  /api/v1/sessions/{sessionId}/agents:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    post:
      tags: [agents]
      operationId: joinSession
      summary: Join a session as a new agent (join token)
      description: >-
        Makes a new agent (`a1`, `a2`, …) with its own agent token. Any credential of the
        session is accepted (join, agent or admin), but the join link is what phones use.
        `displayName` is required (not null). The name is checked by `CheckText` (1–32
        Unicode characters of valid UTF-8, no control, invisible or text-direction characters),
        stored in NFC and trimmed, refused when blank or when it mixes look-alike scripts, and
        compared case-folded by its UTS #39 skeleton with the names already taken.
      x-bionic-pattern: '/api/v1/sessions/([^/]+)/agents'
      security:
        - joinToken: []
        - agentToken: []
        - adminToken: []
        - laptopKey: []
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/JoinRequest'
      responses:
        '201':
          description: Joined. The agent's id and token, and the session.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JoinResponse'
        '400':
          description: >-
            Not `Content-Type: application/json`; an empty body; malformed JSON, a key given
            twice, an unknown field or a mistyped value; `displayName` missing or null, too
            long, not UTF-8, with control, invisible or text-direction characters, blank, or
            mixing look-alike scripts; or a malformed request head.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/OtherSession'
        '404':
          description: No such session (told only to the laptop key or the admin token).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '409':
          description: >-
            The name is taken in this session, or one that looks like it (`the name '…' is
            taken in this session …`).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          description: >-
            The session has ended (`this session has ended: …`) or is archived, or an archived
            session asked without its join token or the admin's credential.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          description: >-
            The session has the most agents it can take (256, revoked ones not counted), the
            gateway holds the most agents it can (2048), too many joins to this session (burst
            120, then 2 a second); or the shared per-address limits.
          headers:
            Retry-After:
              $ref: '#/components/headers/RetryAfter'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          description: >-
            The agent could not be stored; or the listener's connections are all taken (plain
            HTTP, with `Retry-After: 5`).
          headers:
            Retry-After:
              $ref: '#/components/headers/RetryAfter'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
    get:
      tags: [agents]
      operationId: listAgents
      summary: The session's agents (join, agent or admin)
      x-bionic-pattern: '/api/v1/sessions/([^/]+)/agents'
      security:
        - joinToken: []
        - joinTokenQuery: []
        - agentToken: []
        - agentTokenQuery: []
        - adminToken: []
        - adminTokenQuery: []
        - laptopKey: []
        - laptopKeyQuery: []
      responses:
        '200':
          description: Every agent that joined, revoked ones included.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/AgentList'
        '400':
          $ref: '#/components/responses/MalformedRequest'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/OtherSession'
        '404':
          description: No such session (told only to the laptop key or the admin token).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          description: >-
            The session is archived (its agents are no longer listed, for the admin and its join
            token too).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          $ref: '#/components/responses/ConnectionsFull'

  /api/v1/sessions/{sessionId}/agents/{agentId}:
    parameters:
      - $ref: '#/components/parameters/SessionId'
      - $ref: '#/components/parameters/AgentId'
    delete:
      tags: [agents]
      operationId: revokeAgent
      summary: Revoke an agent's token (laptop key or admin token)
      description: >-
        The agent's token stops working at once and across restarts (401 afterwards), its
        event streams end, and it is announced as left (AgentState on DDS; a publishing failure
        is logged, not answered). Revoking it again answers the same.
      x-bionic-pattern: '/api/v1/sessions/([^/]+)/agents/([^/]+)'
      security:
        - laptopKey: []
        - adminToken: []
      responses:
        '204':
          description: Revoked; no body.
        '400':
          $ref: '#/components/responses/MalformedRequest'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/NotAdmin'
        '404':
          description: >-
            No such agent (`no agent '…'`), or no such session (told only to the laptop key or
            the admin token).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          description: >-
            The session is archived (for the admin too), or an archived session asked without
            the admin's credential.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          description: >-
            The revocation could not be stored; or the listener's connections are all taken
            (plain HTTP, with `Retry-After: 5`).
          headers:
            Retry-After:
              $ref: '#/components/headers/RetryAfter'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'

  /api/v1/sessions/{sessionId}/agents/{agentId}/state:
    parameters:
      - $ref: '#/components/parameters/SessionId'
      - $ref: '#/components/parameters/AgentId'
    post:
      tags: [agents]
      operationId: postAgentState
      summary: Post that agent's position (that agent's token)
      description: >-
        Sent when the position changes and at least every 10 s. Required (not null):
        `fix.latDeg`, `fix.lonDeg`, `fix.accuracyM`. Rules (`CheckFix`): latitude -90…90,
        longitude -180…180, not both 0, accuracy 0–1000 m, heading (optional) 0–360. The first
        fix within the session's `maxGpsAccuracyM` places a centred session's grid (stored
        before it is used). Checked in this order: credentials, the agent, the per-agent rate,
        the body.
      x-bionic-pattern: '/api/v1/sessions/([^/]+)/agents/([^/]+)/state'
      security:
        - agentToken: []
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/AgentStateRequest'
      responses:
        '200':
          description: Whether the fix is on the grid, its cell, the newest goal, the session.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/AgentStateResponse'
        '400':
          description: >-
            Not `Content-Type: application/json`; an empty body; malformed JSON, a key given
            twice, an unknown field or a mistyped value; a required fix field missing or null;
            a fix out of range; the grid this fix would place is invalid; or a malformed
            request head.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/NotThatAgent'
        '404':
          description: >-
            No such session (told only to the laptop key or the admin token, which is then
            refused anyway).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          description: >-
            The session has ended (`this session has ended: …`); or the session is archived and
            the request carries neither its join token nor the admin's credential (its agents'
            tokens, no token, an unknown one).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/AgentRateLimited'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          description: >-
            The session's grid could not be stored (`cannot store the session's grid (…); send
            the fix again`); or the listener's connections are all taken (plain HTTP, with
            `Retry-After: 5`).
          headers:
            Retry-After:
              $ref: '#/components/headers/RetryAfter'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'

  /api/v1/sessions/{sessionId}/agents/{agentId}/goal:
    parameters:
      - $ref: '#/components/parameters/SessionId'
      - $ref: '#/components/parameters/AgentId'
    get:
      tags: [agents]
      operationId: getAgentGoal
      summary: That agent's newest goal (that agent's token)
      x-bionic-pattern: '/api/v1/sessions/([^/]+)/agents/([^/]+)/goal'
      security:
        - agentToken: []
        - agentTokenQuery: []
      responses:
        '200':
          description: The newest goal.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Goal'
        '400':
          $ref: '#/components/responses/MalformedRequest'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/NotThatAgent'
        '404':
          description: >-
            `no goal yet`; or no such session (told only to the laptop key or the admin token,
            which is then refused anyway).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          description: >-
            The session is archived and the request carries neither its join token nor the
            admin's credential (its agents' tokens, no token, an unknown one).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          $ref: '#/components/responses/ConnectionsFull'

  /api/v1/sessions/{sessionId}/measurements:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    post:
      tags: [readings]
      operationId: postMeasurement
      summary: Post a reading (an agent token; the reading is that agent's)
      description: >-
        Required (not null): `readingId`, `takenUnixMs`, `fix.latDeg`, `fix.lonDeg`,
        `fix.accuracyM`, `value`. `readingId` is chosen by the phone and reused on retry: the
        same id with the same content answers 200 with `duplicate: true` and stores nothing; with
        other content it is 409. The reading is journaled (SQLite, synchronous) before the
        answer, then published on DDS (a publishing failure is logged, not answered). Checked
        in this order: credentials, the per-agent rate, the body, the reading's own rules
        (`CheckReadingRequest`), duplicates, the session's end, the bounds, the GPS accuracy,
        the grid (placed by a centred session's first reading), the position and value.
      x-bionic-pattern: '/api/v1/sessions/([^/]+)/measurements'
      security:
        - agentToken: []
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/MeasurementRequest'
      responses:
        '201':
          description: A new reading, accepted and journaled.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/MeasurementResponse'
        '200':
          description: >-
            A retry of a reading accepted before (`duplicate: true`, its original `agentSeq`);
            nothing new was stored.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/MeasurementResponse'
        '400':
          description: >-
            Not `Content-Type: application/json`; an empty body; malformed JSON, a key given
            twice, an unknown field or a mistyped value; a required field missing or null;
            `readingId` not 1–128 of `A-Z a-z 0-9 . _ : -`; a fix out of range; `sentUnixMs`
            more than a year from the laptop's clock; `takenUnixMs` not positive; `value` or a
            sensor channel not finite; `sensor.sensorId` over 64 characters, with other
            characters, or not starting with a letter or digit; `source` not `ble`, `manual` or
            empty; a grid this reading would place that is invalid; a reading the session layer
            finds malformed or not finite; or a malformed request head.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          description: >-
            A join token (`this needs an agent token (join the session first)`), the laptop key
            or the admin token (`readings are posted with an agent token`), or a token of another
            session; or the shared API guard.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '404':
          description: >-
            No such session (told only to the laptop key or the admin token, which is then
            refused anyway).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '409':
          description: >-
            The reading id was sent before with other content (`readingId … was sent before
            with other content`).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          description: >-
            The session has ended and the reading was taken after the end (or the session
            never got a grid); or the session is archived and the request carries neither its
            join token nor the admin's credential (its agents' tokens, no token, an unknown
            one).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '422':
          description: >-
            Well-formed but refused: `takenUnixMs` (on the laptop's clock) more than 7 days old
            or more than 10 minutes ahead; a sensor channel outside the TEROS-12's range (VWC
            0–0.70 m³/m³, -40…60 °C, 0–20000 µS/cm) or one of its error values (-9999, -9992,
            -9991); the session holds the most readings it can (20000) or the gateway does
            (400000); GPS accuracy worse than the session's `maxGpsAccuracyM`; the position
            outside the field or in an obstacle cell; `value` outside the session's range.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '429':
          $ref: '#/components/responses/AgentRateLimited'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          description: >-
            The journal cannot be written (`journal: …`; nothing was acknowledged, and the
            `agentSeq` is not used); the same reading id is being stored at this moment (`send it
            again shortly`); a centred session's grid could not be stored; or the listener's
            connections are all taken (plain HTTP, with `Retry-After: 5`).
          headers:
            Retry-After:
              $ref: '#/components/headers/RetryAfter'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'

  /api/v1/sessions/{sessionId}/readings:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    get:
      tags: [readings]
      operationId: listReadings
      summary: The session's readings in arrival order, a page at a time (join, agent or admin)
      description: >-
        Every reading of the session (phones' and any arriving on DDS), in arrival order with
        its 1-based `index`. Archived sessions are read from the store.
      x-bionic-pattern: '/api/v1/sessions/([^/]+)/readings'
      security:
        - joinToken: []
        - joinTokenQuery: []
        - agentToken: []
        - agentTokenQuery: []
        - adminToken: []
        - adminTokenQuery: []
        - laptopKey: []
        - laptopKeyQuery: []
      parameters:
        - name: after
          in: query
          required: false
          description: >-
            The last index you have (the previous page's `nextAfter`); readings after it are
            listed. Read with `atol`: a value that is not a number counts as 0.
          schema:
            type: integer
            format: int64
            minimum: 0
            default: 0
        - name: limit
          in: query
          required: false
          description: At most this many readings (1 to 1000); read with `atol`.
          schema:
            type: integer
            format: int32
            minimum: 1
            maximum: 1000
            default: 200
      responses:
        '200':
          description: A page of readings and the index to continue after.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ReadingList'
        '400':
          description: >-
            `after must be ≥ 0 and limit 1 to 1000`; or a malformed request head.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/OtherSession'
        '404':
          description: No such session (told only to the laptop key or the admin token).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          $ref: '#/components/responses/ArchivedSession'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          $ref: '#/components/responses/StoreOrConnections'

  /api/v1/sessions/{sessionId}/events:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    get:
      tags: [events]
      operationId: streamEvents
      summary: The session's Server-Sent Events (join, agent or admin)
      description: >-
        A `text/event-stream` that stays open while the access it was opened with lasts
        (revoking its agent, replacing the join token it was opened with, or ending the
        session ends it; the end's `session` event is its last). An agent token's stream gets
        the events for that agent (`session`, `goal`, `map`); a join or admin stream (a
        dashboard) gets `session`, `map`, `agents` and `reading`. The stream starts with
        `retry: 2000`, then — unless `Last-Event-ID` is given — the current state (`session`,
        the agent's newest `goal`, the newest `map`, and for dashboards `agents`). Each event
        is `id: N`, `event: TYPE`, `data: JSON` (the schema named in `x-bionic-events`). When
        nothing was sent for the heartbeat interval (5 s by default) a `heartbeat` event comes
        without an `id:`, `data: {"intervalMs": 5000}`. At most 4 streams per agent, 32
        dashboard streams per session, 192 streams per session in all, 512 in all (both
        listeners together).
      x-bionic-pattern: '/api/v1/sessions/([^/]+)/events'
      x-bionic-events:
        session: '#/components/schemas/Session'
        goal: '#/components/schemas/Goal'
        map: '#/components/schemas/MapSummary'
        agents: '#/components/schemas/AgentList'
        reading: '#/components/schemas/Reading'
        heartbeat: '#/components/schemas/Heartbeat'
      security:
        - joinToken: []
        - joinTokenQuery: []
        - agentToken: []
        - agentTokenQuery: []
        - adminToken: []
        - adminTokenQuery: []
        - laptopKey: []
        - laptopKeyQuery: []
      parameters:
        - name: Last-Event-ID
          in: header
          required: false
          description: >-
            The id of the last event received (EventSource sends it when it reconnects): the
            events missed since are replayed, or — when they have left the gateway's ring of
            4096 — the current state. Absent or 0: the current state.
          schema:
            type: string
      responses:
        '200':
          description: The event stream (chunked).
          headers:
            Cache-Control:
              $ref: '#/components/headers/CacheControlNoCache'
            X-Accel-Buffering:
              $ref: '#/components/headers/XAccelBuffering'
          content:
            text/event-stream:
              schema:
                type: string
                description: >-
                  Server-Sent Events: `retry: 2000`, then events `id: N\nevent:
                  TYPE\ndata: JSON\n\n` of the types in `x-bionic-events`.
        '204':
          description: >-
            The session has ended (or is archived): nothing more will happen, and 204 tells an
            EventSource to stop reconnecting.
        '400':
          $ref: '#/components/responses/MalformedRequest'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/OtherSession'
        '404':
          description: No such session (told only to the laptop key or the admin token).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          $ref: '#/components/responses/ArchivedSession'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          description: >-
            This session has the most event streams it may hold (192), the most dashboard
            streams (32), or this agent the most (4) — with `Retry-After: 10`; or the shared
            per-address limits.
          headers:
            Retry-After:
              $ref: '#/components/headers/RetryAfter'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          description: >-
            The gateway has the most event streams it serves (512), with `Retry-After: 10`; or
            the listener's connections are all taken (plain HTTP, with `Retry-After: 5`).
          headers:
            Retry-After:
              $ref: '#/components/headers/RetryAfter'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'

  /api/v1/sessions/{sessionId}/map:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    get:
      tags: [maps]
      operationId: getMap
      summary: The newest kriged map (join, agent or admin)
      description: >-
        Both layers row-major from row 0 (south), with their ranges. One JSON per map version,
        shared by every caller. An ended session's map is read from the store.
      x-bionic-pattern: '/api/v1/sessions/([^/]+)/map'
      security:
        - joinToken: []
        - joinTokenQuery: []
        - agentToken: []
        - agentTokenQuery: []
        - adminToken: []
        - adminTokenQuery: []
        - laptopKey: []
        - laptopKeyQuery: []
      responses:
        '200':
          description: The map.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Map'
        '400':
          $ref: '#/components/responses/MalformedRequest'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/OtherSession'
        '404':
          description: >-
            `no map yet`; or no such session (told only to the laptop key or the admin token).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          $ref: '#/components/responses/ArchivedSession'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          $ref: '#/components/responses/StoreOrConnections'

  /api/v1/sessions/{sessionId}/map.png:
    parameters:
      - $ref: '#/components/parameters/SessionId'
    get:
      tags: [maps]
      operationId: getMapPng
      summary: The newest map as a PNG picture (join, agent or admin)
      description: >-
        North up, one cell = `scale` pixels; a scale that would make the longer side more than
        2048 pixels (`max_map_png_side_px`) is lowered to fit. One rendering per map version,
        layer and scale, shared by every caller (`Cache-Status` says which). The map is looked
        up before the parameters are checked.
      x-bionic-pattern: '/api/v1/sessions/([^/]+)/map\.png'
      security:
        - joinToken: []
        - joinTokenQuery: []
        - agentToken: []
        - agentTokenQuery: []
        - adminToken: []
        - adminTokenQuery: []
        - laptopKey: []
        - laptopKeyQuery: []
      parameters:
        - name: layer
          in: query
          required: false
          description: Which layer to draw.
          schema:
            type: string
            enum: [estimate, variance]
            default: estimate
        - name: scale
          in: query
          required: false
          description: >-
            Pixels per cell, 1 to 32 (read with `atoi`: a value that is not a number is 0, and
            refused).
          schema:
            type: integer
            format: int32
            minimum: 1
            maximum: 32
            default: 8
      responses:
        '200':
          description: The PNG picture.
          headers:
            Cache-Status:
              $ref: '#/components/headers/CacheStatus'
          content:
            image/png:
              schema:
                type: string
                format: binary
        '400':
          description: >-
            `layer must be estimate or variance`; `scale must be 1 to 32`; the picture cannot be
            encoded; or a malformed request head.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '401':
          $ref: '#/components/responses/Unauthenticated'
        '403':
          $ref: '#/components/responses/OtherSession'
        '404':
          description: >-
            `no map yet`; or no such session (told only to the laptop key or the admin token).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '410':
          $ref: '#/components/responses/ArchivedSession'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          description: libpng failed; or a handler exception.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '503':
          $ref: '#/components/responses/StoreOrConnections'

  /{file}:
    get:
      tags: [pages]
      operationId: getStaticFile
      summary: A file of the web app (the dashboard at `/`, the phone page at `/app/`)
      description: >-
        The catch-all GET route: serves files under the web app folder. A path under `/api/`
        that no API route matched is 404 `no such endpoint`. Not served (404 `no such file`):
        `..` (plain or encoded), `%2e`, `%2f` or `%5c` anywhere, a backslash or NUL, any
        segment starting with `.`, `node_modules` at any depth, and `test`, `package.json`,
        `package-lock.json`, `README.md` at the folder's top level; a symbolic link leading out
        of the folder. A directory (or `/`) means its `index.html`. Not under `/api/`, so the
        Host and origin checks do not apply (except to unmatched `/api/` paths).
      x-bionic-pattern: '/.*'
      security: []
      parameters:
        - name: file
          in: path
          required: true
          description: >-
            The rest of the URL path after the leading `/`; it may contain further `/`
            (the route is the regular expression `/.*`).
          schema:
            type: string
      responses:
        '200':
          description: >-
            The file, typed by its extension (`.html`, `.js`/`.mjs`, `.css`, `.svg`, `.png`,
            `.json`, `.webmanifest`, `.ico`; anything else as text/plain).
          headers:
            Cache-Control:
              $ref: '#/components/headers/CacheControlNoCache'
          content:
            text/html; charset=utf-8:
              schema:
                type: string
            text/javascript; charset=utf-8:
              schema:
                type: string
            text/css; charset=utf-8:
              schema:
                type: string
            image/svg+xml:
              schema:
                type: string
            image/png:
              schema:
                type: string
                format: binary
            application/json:
              schema: {}
            application/manifest+json:
              schema:
                type: object
            image/x-icon:
              schema:
                type: string
                format: binary
            text/plain; charset=utf-8:
              schema:
                type: string
        '206':
          description: >-
            One range of the file (`Range` with a single range; httplib answers it with
            `Content-Range`).
          headers:
            Cache-Control:
              $ref: '#/components/headers/CacheControlNoCache'
            Content-Range:
              $ref: '#/components/headers/ContentRange'
          content:
            '*/*':
              schema:
                type: string
                format: binary
        '400':
          $ref: '#/components/responses/MalformedRequest'
        '403':
          description: >-
            Only for a path under `/api/` that no API route matched: the shared API guard (a
            page of another origin, or a loopback request whose Host is not the laptop).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '404':
          description: >-
            `no such file` (also for every refused path, and `the web app folder … does not
            exist`); `no such endpoint` for a path under `/api/` no route matched.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '411':
          $ref: '#/components/responses/LengthRequired'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '414':
          $ref: '#/components/responses/UriTooLong'
        '416':
          description: >-
            More than one range asked for (`one range at most`), with `Accept-Ranges: bytes`.
          headers:
            Accept-Ranges:
              $ref: '#/components/headers/AcceptRanges'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '429':
          $ref: '#/components/responses/TooManyRequests'
        '431':
          $ref: '#/components/responses/HeadTooLarge'
        '500':
          $ref: '#/components/responses/InternalError'
        '503':
          $ref: '#/components/responses/ConnectionsFull'

components:
  securitySchemes:
    laptopKey:
      type: http
      scheme: bearer
      description: >-
        The laptop key: `Authorization: Bearer <key>`, 64 hex digits (256 bits) kept in the
        gateway's `laptop.key` (mode 0600; `bionic up` makes a new one at each start and prints
        the dashboard link `http://127.0.0.1:8080/#laptop=<key>`). Counts only on the loopback
        listener (plain HTTP from 127.0.0.1 or ::1); on the HTTPS listener it is an unknown
        token (401). Allows everything but acting as an agent (admin role).
    laptopKeyQuery:
      type: apiKey
      in: query
      name: token
      description: The laptop key as `?token=<key>`, on GET only, on the loopback listener only.
    adminToken:
      type: http
      scheme: bearer
      description: >-
        The admin token: `Authorization: Bearer <token>`, printed by the gateway at start
        (`gateway: admin token …`; 32 hex digits unless `--admin-token` gives one). Counts on
        both listeners. Allows the same as the laptop key.
    adminTokenQuery:
      type: apiKey
      in: query
      name: token
      description: The admin token as `?token=<token>`, on GET only.
    joinToken:
      type: http
      scheme: bearer
      description: >-
        A session's join token: `Authorization: Bearer <token>`, 32 hex digits (HMAC-SHA256 of
        the session and a random nonce under the gateway's `join.key`, truncated to 128 bits),
        in the join URL's fragment (`/app/#s=<session>&t=<token>`). Joins the session and reads
        it (session, QR code, agents, readings, map, events, exports). Replaced by
        `POST …/join-token`.
    joinTokenQuery:
      type: apiKey
      in: query
      name: token
      description: >-
        The join token as `?token=<token>`, on GET only (for EventSource, `<img src>` and
        download links, which cannot send headers).
    agentToken:
      type: http
      scheme: bearer
      description: >-
        An agent's token: `Authorization: Bearer <token>`, 64 hex digits (256 bits from
        OpenSSL's RAND_bytes), given once by `POST …/agents`. Posts that agent's state and
        readings, reads its goal and its event stream, and everything a join token allows.
        Revoked by `DELETE …/agents/{agentId}`; refused (410) once the session is archived.
    agentTokenQuery:
      type: apiKey
      in: query
      name: token
      description: The agent token as `?token=<token>`, on GET only.

  parameters:
    SessionId:
      name: sessionId
      in: path
      required: true
      description: >-
        The session id (`s-` and 6 hex digits, as the gateway makes them); the route matches
        `[^/]+`.
      schema:
        type: string
    AgentId:
      name: agentId
      in: path
      required: true
      description: The agent id (`a1`, `a2`, …); the route matches `[^/]+`.
      schema:
        type: string

  headers:
    RetryAfter:
      description: >-
        Seconds to wait: 1 for a rate limit (the default on every 429), 10 for failed logins
        and for event streams, 5 for a connection refused by the plain-HTTP listener's cap.
        Not sent with the other 503 answers.
      schema:
        type: integer
    ContentDispositionCsv:
      description: >-
        `attachment; filename="<base>.csv"`, where `<base>` (store::ExportBaseName) is the
        session's name reduced to `A-Z a-z 0-9 - _` (other runs of characters become one `-`,
        at most 60; the session id when nothing is left), `_`, and the creation date
        `YYYY-MM-DD`.
      schema:
        type: string
    ContentDispositionGeoJson:
      description: >-
        `attachment; filename="<base>.geojson"` (`<base>` as for the CSV).
      schema:
        type: string
    ContentDispositionGpkg:
      description: '`attachment; filename="<base>.gpkg"` (`<base>` as for the CSV).'
      schema:
        type: string
    ContentDispositionTif:
      description: >-
        `attachment; filename="<base>_map.tif"`, or `<base>_map_cog.tif` with `layout=cog`
        (`<base>` as for the CSV).
      schema:
        type: string
    CacheControlNoCache:
      description: Always `no-cache`.
      schema:
        type: string
        enum: [no-cache]
    XAccelBuffering:
      description: Always `no` (a proxy in front must not buffer the stream).
      schema:
        type: string
        enum: ['no']
    CacheStatus:
      description: >-
        RFC 9211: `bionic-gateway; hit` for a shared rendering, `bionic-gateway; fwd=miss;
        stored` for a new one.
      schema:
        type: string
        enum: ['bionic-gateway; hit', 'bionic-gateway; fwd=miss; stored']
    ContentRange:
      description: The range answered (`bytes first-last/length`), set by httplib.
      schema:
        type: string
    AcceptRanges:
      description: Always `bytes`.
      schema:
        type: string
        enum: [bytes]
    Connection:
      description: '`close`: the connection is closed after this answer.'
      schema:
        type: string
        enum: [close]
    ContentSecurityPolicy:
      description: >-
        On every answer: `default-src 'self'; script-src 'self'; style-src 'self'; img-src
        'self' data: blob:; connect-src 'self'; font-src 'self'; manifest-src 'self';
        worker-src 'self'; object-src 'none'; base-uri 'none'; form-action 'self';
        frame-ancestors 'none'`.
      schema:
        type: string
    XContentTypeOptions:
      description: On every answer, `nosniff`.
      schema:
        type: string
        enum: [nosniff]
    XFrameOptions:
      description: On every answer, `DENY`.
      schema:
        type: string
        enum: [DENY]
    ReferrerPolicy:
      description: On every answer, `no-referrer`.
      schema:
        type: string
        enum: [no-referrer]
    CrossOriginOpenerPolicy:
      description: On every answer, `same-origin`.
      schema:
        type: string
        enum: [same-origin]
    CrossOriginResourcePolicy:
      description: On every answer, `same-origin`.
      schema:
        type: string
        enum: [same-origin]
    StrictTransportSecurity:
      description: On every answer of the HTTPS listener, `max-age=31536000`.
      schema:
        type: string
        enum: [max-age=31536000]

  responses:
    MalformedRequest:
      description: >-
        httplib could not parse the request head (`malformed request`).
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    AdminPostNotJson:
      description: >-
        The request does not say `Content-Type: application/json` (`this needs Content-Type:
        application/json`: an admin POST must, so that a page of another origin cannot send it
        without a CORS preflight); or a malformed request head.
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    Unauthenticated:
      description: >-
        No token (`a token is required (Authorization: Bearer or ?token=)`, or on the loopback
        listener `the laptop's listener needs the laptop key: …`), or an unknown, replaced or
        revoked one (`unknown token: …`), including the laptop key on the HTTPS listener. Counts
        as a failed login for the address.
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    OtherSession:
      description: >-
        A join or agent token of another session (`this token belongs to another session`); or
        the shared API guard (a page of another origin, or a loopback request whose Host is not
        127.0.0.1, localhost or [::1]). Counts as a failed login for the address.
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    NotAdmin:
      description: >-
        A join or agent token (`this needs the laptop key or the admin token`), or a token of
        another session; or the shared API guard. Counts as a failed login for the address.
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    NotThatAgent:
      description: >-
        A join token (`this needs an agent token (join the session first)`); another agent's
        token (`this token belongs to another agent`); the laptop key or the admin token (`this
        needs that agent's token (the admin is not an agent)`); a token of another session; or
        the shared API guard. Counts as a failed login for the address.
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    ForeignOrigin:
      description: >-
        The shared API guard: a request a browser marks as made by a page of another origin
        (`requests from pages of another origin are refused`), or on the loopback listener a
        Host other than 127.0.0.1, localhost or [::1].
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    ArchivedSession:
      description: >-
        The session is archived and the request carries neither its join token nor the admin's
        credential (no token, an unknown one, one of its agents' tokens, or a token of another
        session): `this session has ended: …`.
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    AgentRateLimited:
      description: >-
        Too many requests from this agent (its state and reading posts share a bucket: 10 a
        second, burst 20); or the shared per-address limits.
      headers:
        Retry-After:
          $ref: '#/components/headers/RetryAfter'
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    LengthRequired:
      description: >-
        The body was sent in chunks (`Transfer-Encoding`): send it with a `Content-Length`.
        The connection is closed after the answer.
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    PayloadTooLarge:
      description: >-
        The body is larger than 16384 bytes (by its `Content-Length`, answered before any of it
        is read, for any method; the connection is then closed).
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    UriTooLong:
      description: The URL is longer than httplib takes (8 KiB).
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    TooManyRequests:
      description: >-
        The shared per-address limits (127.0.0.1 exempt): more than 50 requests a second (burst
        200), `Retry-After: 1`; or the address's failed logins used up (0.5 a second, burst 20),
        `Retry-After: 10`.
      headers:
        Retry-After:
          $ref: '#/components/headers/RetryAfter'
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    HeadTooLarge:
      description: >-
        More than 100 header lines, or a request head over 64 KiB (`the request head is larger
        than 64 KiB`, with `Connection: close`). The connection is closed after the answer.
      headers:
        Connection:
          $ref: '#/components/headers/Connection'
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    InternalError:
      description: The handler threw (`the gateway failed on this request`), or another fault.
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    ConnectionsFull:
      description: >-
        Plain-HTTP listener only: the listener serves the most connections it can, or this
        address has 64 open (127.0.0.1 exempt); answered before the request is read, with
        `Retry-After: 5` and `Connection: close`. (The HTTPS listener closes such a connection
        without an answer.)
      headers:
        Retry-After:
          $ref: '#/components/headers/RetryAfter'
        Connection:
          $ref: '#/components/headers/Connection'
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    StoreOrConnections:
      description: >-
        The gateway's store could not be read (an archived or ended session is read from it);
        or the listener's connections are all taken (plain HTTP, with `Retry-After: 5`).
      headers:
        Retry-After:
          $ref: '#/components/headers/RetryAfter'
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'

  schemas:
    Error:
      type: object
      description: Every 4xx and 5xx answer.
      additionalProperties: false
      required: [error]
      properties:
        error:
          type: string
          description: one sentence naming the field and the rule it broke

    Health:
      type: object
      additionalProperties: false
      required:
        - status
        - version
        - uptimeS
        - problems
        - sessions
        - journalPending
        - certificateSha256
        - limits
        - warnings
      properties:
        status:
          type: string
          enum: [ok, degraded]
          description: '"ok" or "degraded"'
        version:
          type: string
        uptimeS:
          type: string
          format: int64
          description: int64 (proto3 JSON string); seconds since the gateway started.
        problems:
          type: array
          description: e.g. "no kriging service seen on DDS"
          items:
            type: string
        sessions:
          type: integer
          format: uint32
          description: active sessions (ended ones are listed, not counted)
        journalPending:
          type: integer
          format: uint32
          description: accepted readings not yet acknowledged by the recorder
        certificateSha256:
          type: string
          description: fingerprint of the HTTPS certificate, AA:BB:…
        limits:
          type: array
          description: every bound the gateway enforces, with its use now
          items:
            $ref: '#/components/schemas/Limit'
        warnings:
          type: array
          description: >-
            What the laptop should know that does not make the gateway degraded, e.g. a join
            link phones may not reach.
          items:
            type: string

    Limit:
      type: object
      description: >-
        One of the gateway's bounds (docs/api.md, "Limits"). A reached bound is also a problem.
      additionalProperties: false
      required: [name, used, max]
      properties:
        name:
          type: string
          description: '"sessions", "agents", "readings", "connections", "eventStreams"'
        used:
          type: integer
          format: uint32
        max:
          type: integer
          format: uint32

    Fix:
      type: object
      description: >-
        WGS84 position of a phone. In requests `latDeg`, `lonDeg` and `accuracyM` are required
        (not null); the gateway refuses (400) a latitude outside -90…90, a longitude outside
        -180…180, both 0, an accuracy outside 0–1000 m, a heading outside 0–360. In answers the
        three are always present and `headingDeg` only when it was given.
      additionalProperties: false
      required: [latDeg, lonDeg, accuracyM]
      properties:
        latDeg:
          type: number
          format: double
          minimum: -90
          maximum: 90
        lonDeg:
          type: number
          format: double
          minimum: -180
          maximum: 180
        accuracyM:
          type: number
          format: double
          minimum: 0
          maximum: 1000
          description: horizontal accuracy radius, metres
        headingDeg:
          type: number
          format: double
          minimum: 0
          maximum: 360
          description: >-
            compass heading clockwise from north, degrees (proto3 `optional`: absent when not
            given)

    Cell:
      type: object
      description: A cell of the session's grid (col east, row north, from 0).
      additionalProperties: false
      properties:
        col:
          type: integer
          format: int32
        row:
          type: integer
          format: int32

    Grid:
      type: object
      description: The grid of a session. The origin is the south-west corner of cell (0, 0).
      additionalProperties: false
      properties:
        originLatDeg:
          type: number
          format: double
        originLonDeg:
          type: number
          format: double
        cellSizeM:
          type: number
          format: double
        widthCells:
          type: integer
          format: uint32
        heightCells:
          type: integer
          format: uint32

    Weights:
      type: object
      description: The planner's weights (SBS).
      additionalProperties: false
      properties:
        expectedValue:
          type: number
          format: double
        uncertainty:
          type: number
          format: double
        preferCenter:
          type: number
          format: double
        preferCloseness:
          type: number
          format: double
        preferCurrentGoal:
          type: number
          format: double
        stepCost:
          type: number
          format: double

    CreateSessionRequest:
      type: object
      description: >-
        A new session. Defaults: variable `vwc` (unit `m3/m3`), `valueMax` 0.7 when both bounds
        are 0, strategy `sbs`, variogram `spherical`, `startTeamSize` 4, `maxGpsAccuracyM` 25.
        A grid is fixed when `grid.widthCells` > 0; otherwise `centreOnFirstAgent` must be true
        with `cellSizeM`, `widthCells`, `heightCells`. Cell size 0.5–1000 m, 2–1000 cells a
        side, at most 250000 cells; obstacles inside the grid and not all of it. The whole body
        stays under 16 KiB.
      additionalProperties: false
      properties:
        name:
          type: string
          description: >-
            At most 64 characters, no control, invisible or text-direction characters; empty:
            `Session <id>`.
        variable:
          type: string
          description: >-
            "vwc", "temperature", "ec" or a custom name (1–32 of `A-Z a-z 0-9 . _ : -`;
            empty: vwc)
        unit:
          type: string
          description: At most 16 characters; empty with variable vwc is m3/m3.
        valueMin:
          type: number
          format: double
        valueMax:
          type: number
          format: double
          description: Must be above `valueMin`.
        grid:
          $ref: '#/components/schemas/Grid'
        centreOnFirstAgent:
          type: boolean
          description: >-
            Either a fixed grid, or a cell size and size with the grid centred on the first
            agent to join (the paper's field procedure).
        cellSizeM:
          type: number
          format: double
        widthCells:
          type: integer
          format: uint32
        heightCells:
          type: integer
          format: uint32
        strategy:
          type: string
          description: a name GET /api/v1/strategies lists; empty its default
        weights:
          $ref: '#/components/schemas/Weights'
        obstacles:
          type: array
          items:
            $ref: '#/components/schemas/Cell'
        readingBudget:
          type: integer
          format: uint32
          description: readings per agent; 0 = no limit
        variogramModel:
          type: string
          description: '"spherical" (default), "exponential", "gaussian", …'
          enum: ['', spherical, sph, exponential, exp, gaussian, gau, matern, mat, stable, exc]
        maxGpsAccuracyM:
          type: number
          format: double
          maximum: 1000
          description: >-
            readings with a worse fix are refused; default 25 m (0 means the default; otherwise
            in (0, 1000])
        fieldGeojson:
          type: string
          description: >-
            The field's shape as a GeoJSON FeatureCollection (WGS84): a polygon feature with
            the property "role": "boundary" and any number with "role": "nogo". The grid is
            then the boundary's bounding box in cells of cell_size_m, and cells outside the
            boundary or touching a no-go area are obstacles (added to `obstacles`). Replaces
            grid / centre_on_first_agent. (A KML document is read too.)
        start:
          type: string
          description: >-
            Where each person starts: "" (the planner's first goal), "users" (people choose),
            or "centre", "edges", "random", "spread", "ring", "ring:R" (R in cells): the first
            goal of each person to join is their spot on it, for start_team_size people
            (default 4).
        startTeamSize:
          type: integer
          format: uint32
          description: 0 means 4; 1 to 256 when `start` names a rule of spots.

    Session:
      type: object
      additionalProperties: false
      required:
        - sessionId
        - name
        - variable
        - unit
        - valueMin
        - valueMax
        - gridDefined
        - strategy
        - obstacles
        - readingBudget
        - active
        - createdUnixMs
        - maxGpsAccuracyM
        - joinUrl
        - agents
        - readings
        - endedUnixMs
        - start
        - startTeamSize
        - readingsMax
      properties:
        sessionId:
          type: string
        name:
          type: string
        variable:
          type: string
        unit:
          type: string
        valueMin:
          type: number
          format: double
        valueMax:
          type: number
          format: double
        grid:
          $ref: '#/components/schemas/Grid'
        gridDefined:
          type: boolean
        strategy:
          type: string
        weights:
          $ref: '#/components/schemas/Weights'
        obstacles:
          type: array
          items:
            $ref: '#/components/schemas/Cell'
        readingBudget:
          type: integer
          format: uint32
        active:
          type: boolean
        createdUnixMs:
          type: string
          format: int64
          description: int64 (proto3 JSON string), Unix milliseconds.
        maxGpsAccuracyM:
          type: number
          format: double
        joinUrl:
          type: string
          description: only for the admin (`""` for everyone else)
        agents:
          type: integer
          format: uint32
          description: agents that joined
        readings:
          type: integer
          format: uint32
          description: readings accepted
        endedUnixMs:
          type: string
          format: int64
          description: when the laptop ended it; 0 while it runs (int64, proto3 JSON string)
        start:
          type: string
          description: the start rule (CreateSessionRequest.start)
        startTeamSize:
          type: integer
          format: uint32
        readingsMax:
          type: integer
          format: uint32
          description: >-
            The most readings it can hold (the gateway's bound, docs/api.md "Limits"); more are
            422.

    SessionList:
      type: object
      additionalProperties: false
      required: [sessions]
      properties:
        sessions:
          type: array
          items:
            $ref: '#/components/schemas/Session'

    CreateSessionResponse:
      type: object
      additionalProperties: false
      required: [joinUrl, joinToken]
      properties:
        session:
          $ref: '#/components/schemas/Session'
        joinUrl:
          type: string
          description: '`<public base URL>/app/#s=<session id>&t=<join token>`'
        joinToken:
          type: string

    JoinRequest:
      type: object
      additionalProperties: false
      required: [displayName]
      properties:
        displayName:
          type: string
          description: >-
            Required (not null). 1–32 Unicode characters of valid UTF-8, no control, invisible
            or text-direction characters, not blank, not mixing look-alike scripts; stored in
            NFC, trimmed; unique in the session by its case-folded UTS #39 skeleton.

    JoinResponse:
      type: object
      additionalProperties: false
      required: [agentId, agentToken]
      properties:
        agentId:
          type: string
        agentToken:
          type: string
        session:
          $ref: '#/components/schemas/Session'

    AgentStateRequest:
      type: object
      description: >-
        A phone's position update between readings. The first one of a session created with
        centre_on_first_agent defines its grid.
      additionalProperties: false
      required: [fix]
      properties:
        fix:
          $ref: '#/components/schemas/Fix'
        stampUnixMs:
          type: string
          format: int64
          description: >-
            int64 (proto3 JSON: a string, or a number in requests). Not used by the gateway,
            which stamps the state with its own clock.

    AgentStateResponse:
      type: object
      additionalProperties: false
      required: [inField]
      properties:
        inField:
          type: boolean
          description: the fix lies on the session's grid
        cell:
          description: when in_field
          allOf:
            - $ref: '#/components/schemas/Cell'
        goal:
          description: the newest goal, when one exists
          allOf:
            - $ref: '#/components/schemas/Goal'
        session:
          description: the session (with its grid, once defined)
          allOf:
            - $ref: '#/components/schemas/Session'

    Sensor:
      type: object
      description: >-
        Raw TEROS-12 channels as relayed by the sensor; each absent when not measured. In
        requests each channel, when present, must be finite (400), inside the TEROS-12's range
        and not one of its error values -9999, -9992, -9991 (422).
      additionalProperties: false
      properties:
        vwcM3m3:
          type: number
          format: double
          description: proto3 `optional`; 0–0.70 m³/m³ in requests.
        temperatureC:
          type: number
          format: double
          description: proto3 `optional`; -40…60 °C in requests.
        ecUsCm:
          type: number
          format: double
          description: proto3 `optional`; 0–20000 µS/cm in requests.
        sensorId:
          type: string
          description: >-
            In requests (400 otherwise): at most 64 of `A-Z a-z 0-9 . _ : - /` and space, not
            starting with a space or `-`. Readings that arrived on DDS are shown as they are.

    MeasurementRequest:
      type: object
      description: >-
        A reading. Required (not null): readingId, takenUnixMs, fix.latDeg, fix.lonDeg,
        fix.accuracyM, value.
      additionalProperties: false
      required: [readingId, takenUnixMs, fix, value]
      properties:
        readingId:
          type: string
          minLength: 1
          maxLength: 128
          pattern: '^[A-Za-z0-9._:-]+$'
          description: chosen by the phone; a retry reuses it
        takenUnixMs:
          type: string
          format: int64
          description: >-
            int64 (proto3 JSON: a string, or a number). Moved onto the laptop's clock by the
            phone's offset when `sentUnixMs` is given; then no more than 7 days old and 10
            minutes ahead (422).
        fix:
          $ref: '#/components/schemas/Fix'
        value:
          type: number
          format: double
          description: >-
            the session's variable; for a BLE reading, the channel it names. Finite, and within
            the session's `valueMin`–`valueMax` (422).
        sensor:
          $ref: '#/components/schemas/Sensor'
        source:
          type: string
          enum: ['', ble, manual]
          description: '"ble" or "manual" (empty: stored as "phone")'
        sentUnixMs:
          type: string
          format: int64
          description: >-
            The phone's clock when it sent this post (each retry anew). With it the gateway
            learns the phone's clock offset and keeps takenUnixMs on the laptop's clock, so a
            phone whose clock is wrong loses nothing; without it takenUnixMs is taken as the
            laptop's time. (int64; more than a year from the laptop's clock is 400.)

    Goal:
      type: object
      additionalProperties: false
      required:
        - seq
        - mapVersion
        - waypointLatDeg
        - waypointLonDeg
        - goalLatDeg
        - goalLonDeg
        - route
        - finished
        - strategy
        - issuedUnixMs
        - forReadingId
        - startSpot
      properties:
        seq:
          type: string
          format: uint64
          description: uint64 (proto3 JSON string)
        mapVersion:
          type: string
          format: uint64
          description: uint64 (proto3 JSON string)
        waypoint:
          $ref: '#/components/schemas/Cell'
        waypointLatDeg:
          type: number
          format: double
        waypointLonDeg:
          type: number
          format: double
        goal:
          $ref: '#/components/schemas/Cell'
        goalLatDeg:
          type: number
          format: double
        goalLonDeg:
          type: number
          format: double
        route:
          type: array
          items:
            $ref: '#/components/schemas/Cell'
        finished:
          type: boolean
        strategy:
          type: string
        issuedUnixMs:
          type: string
          format: int64
          description: int64 (proto3 JSON string)
        forReadingId:
          type: string
        startSpot:
          type: boolean
          description: 'the person''s start spot: walk there for the first reading'

    MeasurementResponse:
      type: object
      additionalProperties: false
      required: [accepted, duplicate, readingId, agentSeq]
      properties:
        accepted:
          type: boolean
        duplicate:
          type: boolean
          description: this reading id was accepted before; nothing new was stored
        readingId:
          type: string
        agentSeq:
          type: integer
          format: uint32
        goal:
          description: the newest goal for this agent; absent until the planner answers
          allOf:
            - $ref: '#/components/schemas/Goal'

    Variogram:
      type: object
      additionalProperties: false
      required: [model, nugget, psill, rangeM, fitted, converged]
      properties:
        model:
          type: string
        nugget:
          type: number
          format: double
        psill:
          type: number
          format: double
        rangeM:
          type: number
          format: double
        fitted:
          type: boolean
        converged:
          type: boolean

    Map:
      type: object
      additionalProperties: false
      required:
        - sessionId
        - version
        - measurementCount
        - widthCells
        - heightCells
        - cellSizeM
        - estimate
        - variance
        - computedUnixMs
        - provisional
        - estimateMin
        - estimateMax
        - varianceMax
        - neighbourhoodNmax
      properties:
        sessionId:
          type: string
        version:
          type: string
          format: uint64
          description: uint64 (proto3 JSON string)
        measurementCount:
          type: integer
          format: uint32
        widthCells:
          type: integer
          format: uint32
        heightCells:
          type: integer
          format: uint32
        cellSizeM:
          type: number
          format: double
        estimate:
          type: array
          description: row-major from row 0 (south)
          items:
            type: number
            format: double
        variance:
          type: array
          items:
            type: number
            format: double
        variogram:
          $ref: '#/components/schemas/Variogram'
        computedUnixMs:
          type: string
          format: int64
          description: int64 (proto3 JSON string)
        provisional:
          type: boolean
          description: before kriging starts (fewer than 3 readings)
        estimateMin:
          type: number
          format: double
        estimateMax:
          type: number
          format: double
        varianceMax:
          type: number
          format: double
        neighbourhoodNmax:
          type: integer
          format: uint32
          description: >-
            How it was kriged: 0 from every reading (global); otherwise each cell from its N
            nearest reading locations (moving neighbourhood, for large sessions).

    MapSummary:
      type: object
      description: What the event streams say about a new map; fetch /map for the layers.
      additionalProperties: false
      required:
        - version
        - measurementCount
        - computedUnixMs
        - provisional
        - cellsSampled
        - meanVariance
        - unmappedShare
        - unmappedReachM
        - neighbourhoodNmax
      properties:
        version:
          type: string
          format: uint64
          description: uint64 (proto3 JSON string)
        measurementCount:
          type: integer
          format: uint32
        variogram:
          $ref: '#/components/schemas/Variogram'
        computedUnixMs:
          type: string
          format: int64
          description: int64 (proto3 JSON string)
        provisional:
          type: boolean
        cellsSampled:
          type: integer
          format: uint32
          description: distinct cells with a reading
        meanVariance:
          type: number
          format: double
          description: over the free cells, under the current variogram
        unmappedShare:
          type: number
          format: double
          minimum: 0
          maximum: 1
          description: >-
            Share (0 to 1) of the free cells whose centre is farther than unmapped_reach_m from
            every reading: it only falls as readings are added, whatever the variogram does.
        unmappedReachM:
          type: number
          format: double
          description: two cell sizes
        neighbourhoodNmax:
          type: integer
          format: uint32
          description: as Map's

    EndSessionResponse:
      type: object
      description: 'POST …/end: the laptop ends a session.'
      additionalProperties: false
      properties:
        session:
          $ref: '#/components/schemas/Session'

    DeleteSessionResponse:
      type: object
      description: >-
        DELETE /api/v1/sessions/{id}?confirm={id}: an ended session is gone from the gateway.
      additionalProperties: false
      required: [sessionId, deleted]
      properties:
        sessionId:
          type: string
        deleted:
          type: boolean

    AgentInfo:
      type: object
      additionalProperties: false
      required:
        - agentId
        - displayName
        - joinedUnixMs
        - lastSeenUnixMs
        - readings
        - active
      properties:
        agentId:
          type: string
        displayName:
          type: string
        joinedUnixMs:
          type: string
          format: int64
          description: int64 (proto3 JSON string)
        lastSeenUnixMs:
          type: string
          format: int64
          description: int64 (proto3 JSON string)
        fix:
          description: newest position
          allOf:
            - $ref: '#/components/schemas/Fix'
        cell:
          $ref: '#/components/schemas/Cell'
        readings:
          type: integer
          format: uint32
        goal:
          $ref: '#/components/schemas/Goal'
        active:
          type: boolean
          description: seen within the last two minutes

    AgentList:
      type: object
      additionalProperties: false
      required: [agents]
      properties:
        agents:
          type: array
          items:
            $ref: '#/components/schemas/AgentInfo'

    Reading:
      type: object
      additionalProperties: false
      required:
        - readingId
        - agentId
        - agentSeq
        - takenUnixMs
        - value
        - source
        - index
      properties:
        readingId:
          type: string
        agentId:
          type: string
        agentSeq:
          type: integer
          format: uint32
        takenUnixMs:
          type: string
          format: int64
          description: int64 (proto3 JSON string), on the laptop's clock.
        fix:
          $ref: '#/components/schemas/Fix'
        cell:
          $ref: '#/components/schemas/Cell'
        value:
          type: number
          format: double
        sensor:
          $ref: '#/components/schemas/Sensor'
        source:
          type: string
        index:
          type: string
          format: uint64
          description: position in the session's reading list, from 1 (uint64, proto3 JSON string)

    ReadingList:
      type: object
      additionalProperties: false
      required: [readings, nextAfter]
      properties:
        readings:
          type: array
          items:
            $ref: '#/components/schemas/Reading'
        nextAfter:
          type: string
          format: uint64
          description: >-
            pass as ?after= to get the readings after these (uint64, proto3 JSON string)

    Strategy:
      type: object
      description: >-
        GET /api/v1/strategies: what a session can be planned by (services/lib/search/strategy.h).
      additionalProperties: false
      required: [name, label, summary, usesMap, singleAgent, external]
      properties:
        name:
          type: string
          description: what CreateSessionRequest.strategy takes
        label:
          type: string
          description: short, for tables and plots ("SBS", "PtP")
        summary:
          type: string
          description: one line for people
        usesMap:
          type: boolean
          description: goals follow the kriging map
        singleAgent:
          type: boolean
          description: for one person only
        external:
          type: boolean
          description: planned by a program outside the project (docs/extending.md)

    StrategyList:
      type: object
      additionalProperties: false
      required: [strategies, defaultStrategy]
      properties:
        strategies:
          type: array
          description: in the registry's order
          items:
            $ref: '#/components/schemas/Strategy'
        defaultStrategy:
          type: string
          description: the one a session without `strategy` gets

    Heartbeat:
      type: object
      description: >-
        Not a proto message: the data of the event streams' `heartbeat` event, written by
        gateway/event_routes.cpp as `{"intervalMs": N}`.
      additionalProperties: false
      required: [intervalMs]
      properties:
        intervalMs:
          type: integer
          description: the heartbeat interval in milliseconds (5000 by default)
