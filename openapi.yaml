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
  /v1/trajectories/synthesize:
    post:
      tags:
      - trajectories
      summary: Synthesise a 4-D trajectory (path, altitude, wind-compensated speed,
        times)
      description: 'Erzberger & Pecsvaradi (1972): lines and arcs through the waypoints,
        constant

        flight-path angles, an airspeed profile meeting the assigned times, the command
        table and

        the time windows. Infeasible inputs answer 200 with ``feasible: false`` and
        diagnostics

        naming the waypoints; malformed ones are a 422. Compute-only: nothing is stored.'
      operationId: synthesize_trajectory
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/SynthesisIn'
        required: true
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SynthesisOut'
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
        '403':
          description: Forbidden
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Entity
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - HTTPBearer: []
  /v1/plans:
    post:
      tags:
      - planning
      summary: Plan a 4-D trajectory that meets an STA
      description: 'Select a path (Ma §4.3) and iterate the SAP (Ma eqs. 1-8) until
        the ETA meets the STA.


        The flight enters the library''s paths at their first waypoint at ``entry_time``;
        winds and

        temperatures come from ``grib_id``. An STA outside every candidate''s ETA
        window is a 422

        whose body carries ``eta_window`` (and each candidate''s window).'
      operationId: create_plan
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/PlanIn'
        required: true
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/PlanOut'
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
        '403':
          description: Forbidden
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
          description: Unprocessable Entity
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - HTTPBearer: []
  /v1/descents/cas-mach-cas:
    post:
      tags:
      - planning
      summary: 'CAS - Mach - CAS descent: M*, top of descent and time window'
      description: 'T_des(M*) and R_des(M*) on openap''s drag and idle thrust; M*
        from Grevtsov eq. 24.


        With ``required_time_s`` and ``distance_to_go_nm`` eq. 24 is solved; with
        only the time,

        ``T_des(M*) = T``. Outside the window M* stops at a bound and the cruise-speed
        correction

        is reported.'
      operationId: plan_cas_mach_cas_descent
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/DescentIn'
        required: true
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/DescentOut'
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
        '403':
          description: Forbidden
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Unprocessable Entity
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - HTTPBearer: []
components:
  schemas:
    CandidateOut:
      properties:
        path_id:
          type: string
          title: Path Id
        feasible:
          type: boolean
          title: Feasible
          description: Whether its window contains the STA
        nominal_time_error_s:
          type: number
          title: Nominal Time Error S
          description: Nominal ETA - STA [s]
        eta_window:
          $ref: '#/components/schemas/PathWindowOut'
      type: object
      required:
      - path_id
      - feasible
      - nominal_time_error_s
      - eta_window
      title: CandidateOut
      description: A path the selection considered.
    CommandOut:
      properties:
        t_s:
          type: number
          title: T S
        x_ft:
          type: number
          title: X Ft
        y_ft:
          type: number
          title: Y Ft
        altitude_ft:
          type: number
          title: Altitude Ft
        heading_deg:
          type: number
          title: Heading Deg
        groundspeed_kt:
          type: number
          title: Groundspeed Kt
        airspeed_kt:
          type: number
          title: Airspeed Kt
        accel_kt_s:
          type: number
          title: Accel Kt S
        turn_radius_ft:
          anyOf:
          - type: number
          - type: 'null'
          title: Turn Radius Ft
        turn:
          anyOf:
          - type: string
            enum:
            - left
            - right
          - type: 'null'
          title: Turn
        fpa_deg:
          type: number
          title: Fpa Deg
        lat_deg:
          anyOf:
          - type: number
          - type: 'null'
          title: Lat Deg
        lon_deg:
          anyOf:
          - type: number
          - type: 'null'
          title: Lon Deg
        heading_true_deg:
          anyOf:
          - type: number
          - type: 'null'
          title: Heading True Deg
      type: object
      required:
      - t_s
      - x_ft
      - y_ft
      - altitude_ft
      - heading_deg
      - groundspeed_kt
      - airspeed_kt
      - accel_kt_s
      - turn_radius_ft
      - turn
      - fpa_deg
      title: CommandOut
      description: 'A command-table row (the paper''s Table 2): state at ``t_s``,
        controls until the next.'
    DescentIn:
      properties:
        aircraft_type:
          type: string
          maxLength: 4
          minLength: 2
          pattern: ^[A-Za-z0-9]+$
          title: Aircraft Type
          description: ICAO type, e.g. A320
        cruise_altitude_ft:
          type: number
          maximum: 60000.0
          minimum: -1500.0
          title: Cruise Altitude Ft
          description: Pressure altitude [ft]
        cruise_mach:
          type: number
          exclusiveMaximum: 1.0
          exclusiveMinimum: 0.1
          title: Cruise Mach
          description: Mach number [-]
        end_altitude_ft:
          type: number
          maximum: 60000.0
          minimum: -1500.0
          title: End Altitude Ft
          description: Pressure altitude [ft]
        cas_kt:
          type: number
          exclusiveMaximum: 400.0
          exclusiveMinimum: 80.0
          title: Cas Kt
          description: CAS of the final constant-CAS part [kt]
        mach_min:
          anyOf:
          - type: number
            exclusiveMaximum: 1.0
            exclusiveMinimum: 0.1
            description: Mach number [-]
          - type: 'null'
          title: Mach Min
        mach_max:
          anyOf:
          - type: number
            exclusiveMaximum: 1.0
            exclusiveMinimum: 0.1
            description: Mach number [-]
          - type: 'null'
          title: Mach Max
        mass_kg:
          anyOf:
          - type: number
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Mass Kg
        wind:
          anyOf:
          - $ref: '#/components/schemas/DescentWindIn'
          - type: 'null'
        track_deg:
          type: number
          maximum: 360.0
          minimum: 0.0
          title: Track Deg
          description: Ground track of the descent (for the wind)
          default: 0.0
        required_time_s:
          anyOf:
          - type: number
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Required Time S
          description: Required time to the end point from now [s]
        distance_to_go_nm:
          anyOf:
          - type: number
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Distance To Go Nm
          description: Distance from here to the end point [NM] (eq. 24)
      type: object
      required:
      - aircraft_type
      - cruise_altitude_ft
      - cruise_mach
      - end_altitude_ft
      - cas_kt
      title: DescentIn
      description: A CAS - M* - CAS idle descent to plan (Grevtsov §4).
      examples:
      - aircraft_type: A320
        cas_kt: 250
        cruise_altitude_ft: 37000
        cruise_mach: 0.78
        distance_to_go_nm: 200
        end_altitude_ft: 10000
        required_time_s: 2000
    DescentOut:
      properties:
        mach:
          type: number
          title: Mach
        top_of_descent_distance_nm:
          type: number
          title: Top Of Descent Distance Nm
          description: 'R_des: TOD lies this far before the end'
        descent_time_s:
          type: number
          title: Descent Time S
        window:
          $ref: '#/components/schemas/DescentWindowOut'
          description: Descent time over [mach_min, mach_max]
        table:
          items:
            $ref: '#/components/schemas/DescentRowOut'
          type: array
          title: Table
        success:
          type: boolean
          title: Success
        message:
          type: string
          title: Message
        mach_min:
          type: number
          title: Mach Min
        mach_max:
          type: number
          title: Mach Max
        mass_kg:
          type: number
          title: Mass Kg
        fuel_kg:
          type: number
          title: Fuel Kg
        arrival_window:
          anyOf:
          - $ref: '#/components/schemas/DescentWindowOut'
          - type: 'null'
          description: Time to the end point (cruise + descent) when distance given
        cruise_groundspeed_kt:
          type: number
          title: Cruise Groundspeed Kt
          description: Cruise ground speed needed
        cruise_speed_change_kt:
          type: number
          title: Cruise Speed Change Kt
          description: Cruise-speed correction (0 inside)
      type: object
      required:
      - mach
      - top_of_descent_distance_nm
      - descent_time_s
      - window
      - table
      - success
      - message
      - mach_min
      - mach_max
      - mass_kg
      - fuel_kg
      - cruise_groundspeed_kt
      - cruise_speed_change_kt
      title: DescentOut
      description: M*, top of descent and time window (Grevtsov eq. 24, Fig. 3).
    DescentRowOut:
      properties:
        mach:
          type: number
          title: Mach
        time_s:
          type: number
          title: Time S
        distance_nm:
          type: number
          title: Distance Nm
      type: object
      required:
      - mach
      - time_s
      - distance_nm
      title: DescentRowOut
      description: T_des and R_des at one M*.
    DescentWindIn:
      properties:
        speed_kt:
          type: number
          maximum: 300.0
          minimum: 0.0
          title: Speed Kt
        direction_from_deg:
          type: number
          maximum: 360.0
          minimum: 0.0
          title: Direction From Deg
          description: Meteorological direction
      type: object
      required:
      - speed_kt
      - direction_from_deg
      title: DescentWindIn
      description: A steady wind during the descent.
    DescentWindowOut:
      properties:
        min_s:
          type: number
          title: Min S
        max_s:
          type: number
          title: Max S
      type: object
      required:
      - min_s
      - max_s
      title: DescentWindowOut
      description: A time range [s].
    DiagnosticOut:
      properties:
        waypoint_index:
          type: integer
          title: Waypoint Index
        waypoint_indices:
          items:
            type: integer
          type: array
          title: Waypoint Indices
        code:
          type: string
          title: Code
        message:
          type: string
          title: Message
      type: object
      required:
      - waypoint_index
      - waypoint_indices
      - code
      - message
      title: DiagnosticOut
      description: Why the synthesis is not feasible; waypoint indices are 0-based
        into the request.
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
    PathWindowOut:
      properties:
        gate_earliest:
          type: string
          format: date-time
          title: Gate Earliest
        gate_nominal:
          type: string
          format: date-time
          title: Gate Nominal
        gate_latest:
          type: string
          format: date-time
          title: Gate Latest
        runway_earliest:
          type: string
          format: date-time
          title: Runway Earliest
        runway_nominal:
          type: string
          format: date-time
          title: Runway Nominal
        runway_latest:
          type: string
          format: date-time
          title: Runway Latest
        sap_min:
          type: number
          title: Sap Min
        sap_max:
          type: number
          title: Sap Max
      type: object
      required:
      - gate_earliest
      - gate_nominal
      - gate_latest
      - runway_earliest
      - runway_nominal
      - runway_latest
      - sap_min
      - sap_max
      title: PathWindowOut
      description: A path's ETA window at the gate and at the runway.
    PlanIn:
      properties:
        callsign:
          type: string
          maxLength: 16
          minLength: 1
          title: Callsign
        aircraft_type:
          type: string
          maxLength: 4
          minLength: 2
          pattern: ^[A-Za-z0-9]+$
          title: Aircraft Type
          description: ICAO type, e.g. A320
        path_library_id:
          type: string
          title: Path Library Id
        path_id:
          anyOf:
          - type: string
          - type: 'null'
          title: Path Id
          description: Force a path; else Ma §4.3 selects
        entry_time:
          type: string
          format: date-time
          title: Entry Time
          description: Time at the paths' first waypoint (UTC)
        sta:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Sta
          description: STA at the runway threshold
        sta_gate:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Sta Gate
          description: STA at the gate (the paths' last waypoint), instead of sta
        grib_id:
          anyOf:
          - type: string
          - type: 'null'
          title: Grib Id
          description: Forecast to fly through; still air and ISA when absent
        tolerance_s:
          type: number
          maximum: 120.0
          exclusiveMinimum: 0.0
          title: Tolerance S
          description: '|ETA - STA| target [s]'
          default: 1.0
        max_iterations:
          type: integer
          maximum: 100.0
          minimum: 1.0
          title: Max Iterations
          default: 20
        mass_kg:
          anyOf:
          - type: number
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Mass Kg
          description: Mass for the fuel estimate
        no_go_areas:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: No Go Areas
          description: GeoJSON FeatureCollection of Polygons to fly around (planner.flyaround)
      type: object
      required:
      - callsign
      - aircraft_type
      - path_library_id
      - entry_time
      title: PlanIn
      description: 'A flight to plan: it enters the path library''s paths at their
        first waypoint.'
      examples:
      - aircraft_type: A320
        callsign: SAS123
        entry_time: '2019-04-10T13:00:00Z'
        grib_id: demo-esgg-era5
        path_library_id: demo-esgg
        sta: '2019-04-10T13:17:00Z'
        tolerance_s: 1.0
    PlanOut:
      properties:
        callsign:
          type: string
          title: Callsign
        aircraft_type:
          type: string
          title: Aircraft Type
        performance_model:
          type: string
          title: Performance Model
          description: The openap type whose data were used
        path_id:
          type: string
          title: Path Id
        target:
          type: string
          enum:
          - runway
          - gate
          title: Target
        selection:
          $ref: '#/components/schemas/SelectionOut'
        sap:
          type: number
          title: Sap
          description: Speed adjustment parameter (Ma eq. 5)
        sap_min:
          type: number
          title: Sap Min
        sap_max:
          type: number
          title: Sap Max
        iterations:
          type: integer
          title: Iterations
        converged:
          type: boolean
          title: Converged
        message:
          type: string
          title: Message
        eta:
          type: string
          format: date-time
          title: Eta
          description: Predicted time at the STA's point
        eta_gate:
          type: string
          format: date-time
          title: Eta Gate
        eta_runway:
          type: string
          format: date-time
          title: Eta Runway
        time_error_s:
          type: number
          title: Time Error S
          description: ETA - STA [s]
        eta_window:
          $ref: '#/components/schemas/WindowOut'
        fuel_kg:
          type: number
          title: Fuel Kg
        mass_kg:
          type: number
          title: Mass Kg
        wind_source:
          type: string
          title: Wind Source
        no_go_areas_applied:
          type: boolean
          title: No Go Areas Applied
          default: false
        trajectory:
          items:
            $ref: '#/components/schemas/TrajectoryPointOut'
          type: array
          title: Trajectory
      type: object
      required:
      - callsign
      - aircraft_type
      - performance_model
      - path_id
      - target
      - selection
      - sap
      - sap_min
      - sap_max
      - iterations
      - converged
      - message
      - eta
      - eta_gate
      - eta_runway
      - time_error_s
      - eta_window
      - fuel_kg
      - mass_kg
      - wind_source
      - trajectory
      title: PlanOut
      description: A 4-D plan that meets the STA.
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
    RunwayIn:
      properties:
        threshold_lat_deg:
          type: number
          maximum: 90.0
          minimum: -90.0
          title: Threshold Lat Deg
        threshold_lon_deg:
          type: number
          maximum: 180.0
          minimum: -180.0
          title: Threshold Lon Deg
        heading_deg:
          type: number
          maximum: 360.0
          minimum: 0.0
          title: Heading Deg
          description: True heading of the landing direction
      type: object
      required:
      - threshold_lat_deg
      - threshold_lon_deg
      - heading_deg
      title: RunwayIn
      description: The runway frame's origin (threshold/touchdown) and true landing
        heading.
    SampleOut:
      properties:
        t_s:
          type: number
          title: T S
        x_ft:
          type: number
          title: X Ft
        y_ft:
          type: number
          title: Y Ft
        altitude_ft:
          type: number
          title: Altitude Ft
        heading_deg:
          type: number
          title: Heading Deg
        groundspeed_kt:
          type: number
          title: Groundspeed Kt
        airspeed_kt:
          type: number
          title: Airspeed Kt
        bank_deg:
          type: number
          title: Bank Deg
        distance_nm:
          type: number
          title: Distance Nm
        lat_deg:
          anyOf:
          - type: number
          - type: 'null'
          title: Lat Deg
        lon_deg:
          anyOf:
          - type: number
          - type: 'null'
          title: Lon Deg
      type: object
      required:
      - t_s
      - x_ft
      - y_ft
      - altitude_ft
      - heading_deg
      - groundspeed_kt
      - airspeed_kt
      - bank_deg
      - distance_nm
      title: SampleOut
      description: Reference state at a sample time.
    SelectionOut:
      properties:
        method:
          type: string
          enum:
          - requested
          - closest_nominal_time
          title: Method
        candidates:
          items:
            $ref: '#/components/schemas/CandidateOut'
          type: array
          title: Candidates
      type: object
      required:
      - method
      - candidates
      title: SelectionOut
      description: How the path was chosen.
    SynthesisIn:
      properties:
        waypoints:
          items:
            $ref: '#/components/schemas/WaypointIn'
          type: array
          maxItems: 200
          minItems: 2
          title: Waypoints
        initial_heading_deg:
          type: number
          maximum: 360.0
          minimum: -360.0
          title: Initial Heading Deg
          description: Heading [deg], clockwise from +x
          default: 0.0
        final_heading_deg:
          type: number
          maximum: 360.0
          minimum: -360.0
          title: Final Heading Deg
          description: Heading [deg], clockwise from +x
          default: 0.0
        initial_airspeed_kt:
          type: number
          maximum: 1000.0
          exclusiveMinimum: 0.0
          title: Initial Airspeed Kt
          description: Airspeed [kt]
        accel_kt_s:
          type: number
          maximum: 20.0
          exclusiveMinimum: 0.0
          title: Accel Kt S
          description: Airspeed acceleration limit [kt/s]
        max_bank_deg:
          anyOf:
          - type: number
            exclusiveMaximum: 90.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Max Bank Deg
        fpa_min_deg:
          type: number
          maximum: 0.0
          minimum: -45.0
          title: Fpa Min Deg
          default: -10.0
        fpa_max_deg:
          type: number
          maximum: 45.0
          minimum: 0.0
          title: Fpa Max Deg
          default: 10.0
        wind:
          anyOf:
          - $ref: '#/components/schemas/WindIn'
          - type: 'null'
        wind_profile:
          anyOf:
          - items:
              $ref: '#/components/schemas/WindLevelIn'
            type: array
            minItems: 1
          - type: 'null'
          title: Wind Profile
          description: Wind by altitude (replaces `wind`), taken per segment
        runway:
          anyOf:
          - $ref: '#/components/schemas/RunwayIn'
          - type: 'null'
        sample_interval_s:
          anyOf:
          - type: number
            maximum: 600.0
            exclusiveMinimum: 0.05
          - type: 'null'
          title: Sample Interval S
        speed_change_rule:
          type: string
          enum:
          - anywhere
          - within_leg
          title: Speed Change Rule
          default: anywhere
      type: object
      required:
      - waypoints
      - initial_airspeed_kt
      - accel_kt_s
      title: SynthesisIn
      description: Inputs of Erzberger's trajectory synthesizer (the paper's Table
        1).
      examples:
      - accel_kt_s: 0.8887
        final_heading_deg: 0.0
        initial_airspeed_kt: 79.9853
        initial_heading_deg: 0.0
        sample_interval_s: 10.0
        waypoints:
        - altitude_ft: 0
          kind: initial
          speed_max_kt: 79.9853
          speed_min_kt: 79.9853
          turn_radius_ft: 4000
          x_ft: 1000
          y_ft: 0
        - altitude_ft: 600
          kind: ordinary
          speed_max_kt: 180.1151
          speed_min_kt: 120.2742
          turn_radius_ft: 4000
          x_ft: 5000
          y_ft: 0
        - altitude_ft: 2000
          kind: final_heading
          speed_max_kt: 180.1151
          speed_min_kt: 120.2742
          turn_radius_ft: 4000
          x_ft: 15000
          y_ft: 0
        - altitude_ft: 1500
          kind: ordinary
          speed_max_kt: 120.2742
          speed_min_kt: 79.9853
          turn_radius_ft: 4000
          x_ft: 3000
          y_ft: -3000
        - altitude_ft: 1000
          kind: ordinary
          speed_max_kt: 79.9853
          speed_min_kt: 65.1732
          turn_radius_ft: 3000
          x_ft: -1500
          y_ft: 4000
        - altitude_ft: 590
          kind: final_heading
          speed_max_kt: 79.9853
          speed_min_kt: 65.1732
          time_s: 300.0
          turn_radius_ft: 1500
          x_ft: -4500
          y_ft: 0
        - altitude_ft: 0
          kind: final_heading
          speed_max_kt: 65.1732
          speed_min_kt: 65.1732
          time_s: 350.0
          turn_radius_ft: 1500
          x_ft: 0
          y_ft: 0
        wind:
          direction_from_deg: 0.0
          speed_kt: 14.8121
    SynthesisOut:
      properties:
        feasible:
          type: boolean
          title: Feasible
        diagnostics:
          items:
            $ref: '#/components/schemas/DiagnosticOut'
          type: array
          title: Diagnostics
        commands:
          items:
            $ref: '#/components/schemas/CommandOut'
          type: array
          title: Commands
        time_windows:
          items:
            $ref: '#/components/schemas/TimeWindowOut'
          type: array
          title: Time Windows
        turns:
          items:
            $ref: '#/components/schemas/TurnOut'
          type: array
          title: Turns
        path_length_nm:
          anyOf:
          - type: number
          - type: 'null'
          title: Path Length Nm
        samples:
          anyOf:
          - items:
              $ref: '#/components/schemas/SampleOut'
            type: array
          - type: 'null'
          title: Samples
      type: object
      required:
      - feasible
      - diagnostics
      - commands
      - time_windows
      - turns
      - path_length_nm
      title: SynthesisOut
      description: The synthesised 4-D trajectory, or why it cannot be flown.
    TimeWindowOut:
      properties:
        waypoint_index:
          type: integer
          title: Waypoint Index
        t_min_s:
          type: number
          title: T Min S
        t_max_s:
          type: number
          title: T Max S
        t_assigned_s:
          type: number
          title: T Assigned S
        t_achieved_s:
          type: number
          title: T Achieved S
        t_min_given_previous_s:
          type: number
          title: T Min Given Previous S
        t_max_given_previous_s:
          type: number
          title: T Max Given Previous S
        speed_level:
          type: number
          title: Speed Level
      type: object
      required:
      - waypoint_index
      - t_min_s
      - t_max_s
      - t_assigned_s
      - t_achieved_s
      - t_min_given_previous_s
      - t_max_given_previous_s
      - speed_level
      title: TimeWindowOut
      description: 'Achievable window at a time-controlled waypoint.


        ``t_min_s``/``t_max_s``: every interval flown fastest/slowest from the start
        (the paper''s

        Tmin/Tmax); ``*_given_previous_s``: given the times met before (the check
        applied).'
    TrajectoryPointOut:
      properties:
        time:
          type: string
          format: date-time
          title: Time
        lat_deg:
          type: number
          title: Lat Deg
        lon_deg:
          type: number
          title: Lon Deg
        altitude_ft:
          type: number
          title: Altitude Ft
        distance_nm:
          type: number
          title: Distance Nm
          description: Ground distance flown from the entry [NM]
        tas_kt:
          type: number
          title: Tas Kt
        cas_kt:
          type: number
          title: Cas Kt
        mach:
          type: number
          title: Mach
        groundspeed_kt:
          type: number
          title: Groundspeed Kt
        heading_deg:
          type: number
          title: Heading Deg
        track_deg:
          type: number
          title: Track Deg
        wind_u_kt:
          type: number
          title: Wind U Kt
        wind_v_kt:
          type: number
          title: Wind V Kt
      type: object
      required:
      - time
      - lat_deg
      - lon_deg
      - altitude_ft
      - distance_nm
      - tas_kt
      - cas_kt
      - mach
      - groundspeed_kt
      - heading_deg
      - track_deg
      - wind_u_kt
      - wind_v_kt
      title: TrajectoryPointOut
      description: One 4-D trajectory sample.
    TurnOut:
      properties:
        waypoint_index:
          type: integer
          title: Waypoint Index
        radius_ft:
          type: number
          title: Radius Ft
        direction:
          type: string
          enum:
          - left
          - right
          title: Direction
        heading_change_deg:
          type: number
          title: Heading Change Deg
        max_bank_deg:
          type: number
          title: Max Bank Deg
      type: object
      required:
      - waypoint_index
      - radius_ft
      - direction
      - heading_change_deg
      - max_bank_deg
      title: TurnOut
      description: A turn and the largest bank angle it needs with the wind.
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
    WaypointIn:
      properties:
        x_ft:
          anyOf:
          - type: number
          - type: 'null'
          title: X Ft
          description: Along the landing direction [ft]
        y_ft:
          anyOf:
          - type: number
          - type: 'null'
          title: Y Ft
          description: Right of the landing direction [ft]
        lat_deg:
          anyOf:
          - type: number
            maximum: 90.0
            minimum: -90.0
          - type: 'null'
          title: Lat Deg
          description: Latitude [deg WGS-84]
        lon_deg:
          anyOf:
          - type: number
            maximum: 180.0
            minimum: -180.0
          - type: 'null'
          title: Lon Deg
          description: Longitude [deg WGS-84]
        altitude_ft:
          type: number
          maximum: 60000.0
          minimum: -1500.0
          title: Altitude Ft
          description: Altitude [ft]
        kind:
          type: string
          enum:
          - initial
          - ordinary
          - final_heading
          title: Kind
        turn_radius_ft:
          anyOf:
          - type: number
            maximum: 500000.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Turn Radius Ft
          description: Turn radius [ft]
        speed_min_kt:
          type: number
          maximum: 1000.0
          exclusiveMinimum: 0.0
          title: Speed Min Kt
          description: Airspeed [kt]
        speed_max_kt:
          type: number
          maximum: 1000.0
          exclusiveMinimum: 0.0
          title: Speed Max Kt
          description: Airspeed [kt]
        time_s:
          anyOf:
          - type: number
            minimum: 0.0
          - type: 'null'
          title: Time S
          description: Assigned time [s] after the initial position (end of turn)
      type: object
      required:
      - altitude_ft
      - kind
      - speed_min_kt
      - speed_max_kt
      title: WaypointIn
      description: 'A waypoint: x/y in the runway frame, or lat/lon with a ``runway``.'
    WindIn:
      properties:
        speed_kt:
          type: number
          maximum: 300.0
          minimum: 0.0
          title: Speed Kt
        direction_from_deg:
          type: number
          maximum: 360.0
          minimum: -360.0
          title: Direction From Deg
      type: object
      required:
      - speed_kt
      - direction_from_deg
      title: WindIn
      description: 'Steady wind (meteorological: the direction it blows from, true).'
    WindLevelIn:
      properties:
        speed_kt:
          type: number
          maximum: 300.0
          minimum: 0.0
          title: Speed Kt
        direction_from_deg:
          type: number
          maximum: 360.0
          minimum: -360.0
          title: Direction From Deg
        altitude_ft:
          type: number
          maximum: 60000.0
          minimum: -1500.0
          title: Altitude Ft
          description: Altitude [ft]
      type: object
      required:
      - speed_kt
      - direction_from_deg
      - altitude_ft
      title: WindLevelIn
      description: One level of a wind profile.
    WindowOut:
      properties:
        earliest:
          type: string
          format: date-time
          title: Earliest
        nominal:
          type: string
          format: date-time
          title: Nominal
        latest:
          type: string
          format: date-time
          title: Latest
      type: object
      required:
      - earliest
      - nominal
      - latest
      title: WindowOut
      description: Earliest and latest achievable times at the STA's point (and the
        nominal one).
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
