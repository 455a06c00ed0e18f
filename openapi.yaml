openapi: 3.1.0
info:
  title: AMAN — Arrival Manager
  description: '

    Ground-based **Arrival Manager**: learns an airport''s real approach paths from
    radar tracks,

    reads GRIB wind forecasts, predicts and plans 4-D trajectories that meet scheduled
    times, and

    assigns conflict-free gate and touchdown times.


    Units are in every field name (`altitude_ft`, `cas_kt`, `distance_nm`, `*_s`);
    instants are

    ISO-8601 UTC. Errors are RFC 9457 `application/problem+json`. Calls other than
    GET need

    `Authorization: Bearer <key>` (roles `viewer` < `planner` < `admin`).

    '
  version: 0.1.0
paths:
  /healthz:
    get:
      tags:
      - health
      summary: 'Liveness: the process answers'
      description: Alive (says nothing about the database).
      operationId: healthz
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Health'
        '500':
          description: Internal Server Error
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
  /readyz:
    get:
      tags:
      - health
      summary: 'Readiness: database reachable, migrations at head'
      description: Ready when the database answers and its schema is at the migration
        head.
      operationId: readyz
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema: {}
        '500':
          description: Internal Server Error
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
        '503':
          description: Not ready
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Ready'
  /v1/jobs/{job_id}:
    get:
      tags:
      - jobs
      summary: A job's status
      description: Status, progress and result (or error) of a job.
      operationId: get_job
      security:
      - HTTPBearer: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobOut'
        '500':
          description: Internal Server Error
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
components:
  schemas:
    HTTPValidationError:
      properties:
        detail:
          items:
            $ref: '#/components/schemas/ValidationError'
          type: array
          title: Detail
      type: object
      title: HTTPValidationError
    Health:
      properties:
        status:
          type: string
          title: Status
      type: object
      required:
      - status
      title: Health
      description: Liveness answer.
    JobOut:
      properties:
        id:
          type: string
          title: Id
        kind:
          type: string
          title: Kind
        status:
          type: string
          enum:
          - queued
          - running
          - succeeded
          - failed
          title: Status
        progress:
          type: number
          maximum: 1.0
          minimum: 0.0
          title: Progress
          description: Fraction done [0..1]
        result:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Result
          description: 'What the job made, e.g. {''path_library_id'': ...}'
        error:
          anyOf:
          - type: string
          - type: 'null'
          title: Error
        created_at:
          type: string
          format: date-time
          title: Created At
        started_at:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Started At
        finished_at:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Finished At
      type: object
      required:
      - id
      - kind
      - status
      - progress
      - created_at
      title: JobOut
      description: A job's state.
    Problem:
      properties:
        type:
          type: string
          title: Type
          description: A URI reference naming the problem.
          default: about:blank
        title:
          type: string
          title: Title
        status:
          type: integer
          title: Status
        detail:
          anyOf:
          - type: string
          - type: 'null'
          title: Detail
        instance:
          anyOf:
          - type: string
          - type: 'null'
          title: Instance
        request_id:
          anyOf:
          - type: string
          - type: 'null'
          title: Request Id
        errors:
          anyOf:
          - items:
              $ref: '#/components/schemas/ProblemItem'
            type: array
          - type: 'null'
          title: Errors
      additionalProperties: true
      type: object
      required:
      - title
      - status
      title: Problem
      description: RFC 9457 problem details.
    ProblemItem:
      properties:
        loc:
          items:
            anyOf:
            - type: string
            - type: integer
          type: array
          title: Loc
        msg:
          type: string
          title: Msg
      type: object
      required:
      - loc
      - msg
      title: ProblemItem
      description: 'One offending input: where (``loc``) and why (``msg``).'
    Ready:
      properties:
        status:
          type: string
          title: Status
        database:
          type: string
          title: Database
        migration:
          anyOf:
          - type: string
          - type: 'null'
          title: Migration
        migration_head:
          anyOf:
          - type: string
          - type: 'null'
          title: Migration Head
      type: object
      required:
      - status
      - database
      - migration
      - migration_head
      title: Ready
      description: 'Readiness answer: database reachable and schema at the code''s
        migration head.'
    ValidationError:
      properties:
        loc:
          items:
            anyOf:
            - type: string
            - type: integer
          type: array
          title: Location
        msg:
          type: string
          title: Message
        type:
          type: string
          title: Error Type
        input:
          title: Input
        ctx:
          type: object
          title: Context
      type: object
      required:
      - loc
      - msg
      - type
      title: ValidationError
  securitySchemes:
    HTTPBearer:
      type: http
      description: 'API key: `Authorization: Bearer <key>`'
      scheme: bearer
tags:
- name: health
  description: Liveness and readiness.
- name: jobs
  description: Long-running work executed outside the request.
- name: weather
  description: GRIB forecasts and 4-D wind/temperature queries.
- name: radar analysis
  description: Tracks, learnt path libraries, flow matching.
- name: trajectories
  description: Erzberger 4-D trajectory synthesis.
- name: planning
  description: 4-D plans meeting an STA; CAS–Mach–CAS descents.
- name: scheduling
  description: Airports, flights, live schedule, solver.
- name: fly-around
  description: Routes around no-go areas.
