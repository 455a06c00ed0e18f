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
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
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
  /v1/weather/grib:
    get:
      tags:
      - weather
      summary: List forecast files
      description: Every stored forecast file, newest first.
      operationId: list_grib
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/GribList'
          links:
            GetGrib:
              operationId: get_grib
              parameters:
                grib_id: $response.body#/items/0/id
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
      security:
      - HTTPBearer: []
    post:
      tags:
      - weather
      summary: Upload a forecast (GRIB1, GRIB2 or NetCDF)
      description: 'Decode u, v (required), t and z/gh (optional) on isobaric levels
        and store the file

        content-addressed. The same bytes answer the existing file (201, same id).
        Not GRIB or

        NetCDF: 415; empty, truncated, without u and v, or u without v: 422 naming
        the reason.'
      operationId: upload_grib
      requestBody:
        content:
          multipart/form-data:
            schema:
              $ref: '#/components/schemas/Body_upload_grib'
        required: true
      responses:
        '201':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/GribOut'
          links:
            GetGrib:
              operationId: get_grib
              parameters:
                grib_id: $response.body#/id
            DeleteGrib:
              operationId: delete_grib
              parameters:
                grib_id: $response.body#/id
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
        '413':
          description: Request Entity Too Large
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: Unsupported Media Type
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
  /v1/weather/grib/{grib_id}:
    get:
      tags:
      - weather
      summary: A forecast file
      description: 'What a stored file holds: variables, levels, valid times, grid,
        bounding box, notes.'
      operationId: get_grib
      security:
      - HTTPBearer: []
      parameters:
      - name: grib_id
        in: path
        required: true
        schema:
          type: string
          title: Grib Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/GribOut'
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
    delete:
      tags:
      - weather
      summary: Delete a forecast file
      description: Delete the file's row, its bytes when no other row uses them, and
        its cached field.
      operationId: delete_grib
      security:
      - HTTPBearer: []
      parameters:
      - name: grib_id
        in: path
        required: true
        schema:
          type: string
          title: Grib Id
      responses:
        '204':
          description: Successful Response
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
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
  /v1/weather/wind:
    post:
      tags:
      - weather
      summary: Wind and temperature at 4-D points
      description: 'Interpolate u, v and T at each point: bilinear in the horizontal,
        linear in time, and in

        the vertical on geopotential height (files with z/gh) or ISA pressure altitude

        (`vertical_coordinate`). Without `grib_id` the newest file covering every
        point answers. A

        point outside the grid, above the top level or outside the time range is a
        422 naming its

        index (`errors[0].loc` = `["body", "points", i, field]`).'
      operationId: query_wind
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/WindQuery'
        required: true
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/WindOut'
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
  /v1/tracks:
    get:
      tags:
      - radar analysis
      summary: List track sets
      description: Every stored track set, newest first.
      operationId: list_tracks
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/TrackSetList'
          links:
            GetTracks:
              operationId: get_tracks
              parameters:
                track_set_id: $response.body#/items/0/id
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
      security:
      - HTTPBearer: []
    post:
      tags:
      - radar analysis
      summary: Upload a track file (CSV, Parquet, JSON records/lines; optionally gzipped)
      description: 'Validate the tracks (required columns, timestamps, per-flight
        order; duplicates and

        impossible points dropped and counted) and store the file content-addressed.
        The same

        bytes with the same preset answer the existing track set (201, same id). Missing
        columns

        are a 422 listing them (`missing_columns`), an unparsable timestamp a 422
        naming the first

        bad 0-based data row (`row`), binary content that is not Parquet or gzip a
        415.'
      operationId: upload_tracks
      requestBody:
        content:
          multipart/form-data:
            schema:
              $ref: '#/components/schemas/Body_upload_tracks'
        required: true
      responses:
        '201':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/TrackSetOut'
          links:
            GetTracks:
              operationId: get_tracks
              parameters:
                track_set_id: $response.body#/id
            DeleteTracks:
              operationId: delete_tracks
              parameters:
                track_set_id: $response.body#/id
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
        '413':
          description: Request Entity Too Large
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: Unsupported Media Type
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
  /v1/tracks/{track_set_id}:
    get:
      tags:
      - radar analysis
      summary: A track set
      description: A track set's contents summary and ingestion report.
      operationId: get_tracks
      security:
      - HTTPBearer: []
      parameters:
      - name: track_set_id
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
          title: Track Set Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/TrackSetOut'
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
    delete:
      tags:
      - radar analysis
      summary: Delete a track set
      description: 'Delete the track set (and its bytes when no other track set uses
        them). Path libraries

        learnt from it are kept.'
      operationId: delete_tracks
      security:
      - HTTPBearer: []
      parameters:
      - name: track_set_id
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
          title: Track Set Id
      responses:
        '204':
          description: Successful Response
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
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
  /v1/track-store/{airport_icao}:
    post:
      tags:
      - radar analysis
      summary: Stream a track file into the airport's track store (stored by UTC day)
      description: 'The file is read in batches (never whole), its points are split
        by UTC day, each flight

        is given to the day of its last point (its landing) and every day it touches
        is merged with

        the stored one (points already stored are duplicates). Each day''s report
        counts the rows

        read, the points dropped by reason and the flights, with the arrivals into
        the airport and

        the others by reason. All the run''s days are written and fsynced before the
        answer, and a

        refused file changes no day. Missing columns, an unparsable timestamp (its
        0-based row) or a

        corrupt file are a 422 naming the file, binary content that is not Parquet
        or gzip a 415.'
      operationId: ingest_track_file
      security:
      - HTTPBearer: []
      parameters:
      - name: airport_icao
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z]{4}$
          title: Airport Icao
      requestBody:
        required: true
        content:
          multipart/form-data:
            schema:
              $ref: '#/components/schemas/Body_ingest_track_file'
      responses:
        '201':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/TrackStoreIngestOut'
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
        '413':
          description: Request Entity Too Large
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: Unsupported Media Type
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
  /v1/track-store/{airport_icao}/days:
    get:
      tags:
      - radar analysis
      summary: The stored days of the airport's track store, with their reports
      description: 'Every stored day in the range (all when omitted), oldest first;
        an airport without a

        store has none.'
      operationId: list_track_days
      security:
      - HTTPBearer: []
      parameters:
      - name: airport_icao
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z]{4}$
          title: Airport Icao
      - name: from_day
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            format: date
          - type: 'null'
          description: First UTC day (ISO date)
          title: From Day
        description: First UTC day (ISO date)
      - name: to_day
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            format: date
          - type: 'null'
          description: Last UTC day, inclusive
          title: To Day
        description: Last UTC day, inclusive
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/TrackDayList'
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
        '422':
          description: Unprocessable Entity
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
  /v1/path-libraries:
    post:
      tags:
      - radar analysis
      summary: Learn a path library from a track set (a job)
      description: 'Queue a job that selects the arrivals into the airport, clusters
        them (DTW + Ward) and

        extracts one path per flow. Poll `GET /v1/jobs/{job_id}`: its progress is
        the fraction of

        DTW pairs done, its result `{"path_library_id": ...}`. A track set without
        an arrival

        into the airport fails the job with that message and stores nothing. With
        `track_store`

        the job reads the airport''s stored days `from_day`..`to_day` (UTC, inclusive)
        instead of

        a track set; a range without a stored day is a 422 naming `track_store.from_day`.'
      operationId: create_path_library
      security:
      - HTTPBearer: []
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/PathLibraryBuildIn'
      responses:
        '202':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobAccepted'
          links:
            GetJob:
              operationId: get_job
              parameters:
                job_id: $response.body#/job_id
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
    get:
      tags:
      - radar analysis
      summary: List path libraries
      description: Stored libraries (optionally of one airport), newest first, without
        their geometry.
      operationId: list_path_libraries
      security:
      - HTTPBearer: []
      parameters:
      - name: airport_icao
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            pattern: ^[A-Za-z]{4}$
          - type: 'null'
          title: Airport Icao
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/PathLibraryList'
          links:
            GetPathLibrary:
              operationId: get_path_library
              parameters:
                library_id: $response.body#/items/0/id
            MatchPath:
              operationId: match_path
              parameters:
                library_id: $response.body#/items/0/id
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
        '422':
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
  /v1/path-libraries/{library_id}:
    get:
      tags:
      - radar analysis
      summary: A path library
      description: 'The library in aviation units: per path its waypoints with altitude
        [ft] and ground

        speed [kt] ranges, distance [NM], nominal time [s] and nominal speed profile.'
      operationId: get_path_library
      security:
      - HTTPBearer: []
      parameters:
      - name: library_id
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
          title: Library Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/PathLibraryOut'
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
    put:
      tags:
      - radar analysis
      summary: Create or replace a path library (hand-made or imported)
      description: 'The same shape `GET` returns (its derived fields optional: `distance_to_go_nm`,

        `distance_nm`, `nominal_time_s`). Waypoint ranges must be ordered (min ≤ median
        ≤ max),

        each path needs ≥ 2 waypoints, path ids are unique, the airport must be known.
        201 when

        the id is new, 200 when it replaced a library.'
      operationId: put_path_library
      security:
      - HTTPBearer: []
      parameters:
      - name: library_id
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
          title: Library Id
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/PathLibraryIn'
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/PathLibraryOut'
          links:
            GetPathLibrary:
              operationId: get_path_library
              parameters:
                library_id: $request.path.library_id
            GetPathLibraryGeojson:
              operationId: get_path_library_geojson
              parameters:
                library_id: $request.path.library_id
            MatchPath:
              operationId: match_path
              parameters:
                library_id: $request.path.library_id
            DeletePathLibrary:
              operationId: delete_path_library
              parameters:
                library_id: $request.path.library_id
        '500':
          description: Internal Server Error
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
        '201':
          description: Created
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/PathLibraryOut'
          links:
            GetPathLibrary:
              operationId: get_path_library
              parameters:
                library_id: $request.path.library_id
            GetPathLibraryGeojson:
              operationId: get_path_library_geojson
              parameters:
                library_id: $request.path.library_id
            MatchPath:
              operationId: match_path
              parameters:
                library_id: $request.path.library_id
            DeletePathLibrary:
              operationId: delete_path_library
              parameters:
                library_id: $request.path.library_id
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
    delete:
      tags:
      - radar analysis
      summary: Delete a path library
      description: Delete the library; 409 while an airport's configuration names
        it.
      operationId: delete_path_library
      security:
      - HTTPBearer: []
      parameters:
      - name: library_id
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
          title: Library Id
      responses:
        '204':
          description: Successful Response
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
        '409':
          description: Conflict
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
  /v1/path-libraries/{library_id}/paths.geojson:
    get:
      tags:
      - radar analysis
      summary: The library's paths as GeoJSON LineStrings
      description: 'A FeatureCollection with one LineString per path (`[lon, lat]`
        through its waypoints);

        the properties carry distance [NM], nominal time [s], the waypoint names and
        the median

        altitudes [ft] and ground speeds [kt].'
      operationId: get_path_library_geojson
      security:
      - HTTPBearer: []
      parameters:
      - name: library_id
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
          title: Library Id
      responses:
        '200':
          description: Successful Response
          content:
            application/geo+json:
              schema:
                $ref: '#/components/schemas/PathFeatureCollection'
        '500':
          description: Internal Server Error
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/geo+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/geo+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/geo+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
  /v1/path-libraries/{library_id}/match:
    post:
      tags:
      - radar analysis
      summary: Which flow a live flight is on, and its time to go
      description: 'Only the paths of `runways_in_use` are candidates (all when omitted;
        an unknown runway

        is a 422 naming it). Open-end DTW of the track so far against the beginning
        of each

        candidate path gives its distance to go (the last point projected on it),
        the nominal time

        to go on its speed profile (the members'' median time from there) and the
        time to go

        conditioned on the flight''s own speed and altitude by the library''s time
        model

        (`clustering.time_model`); each candidate''s `probability` is its share of
        the library''s

        arrivals times a Gaussian likelihood of its DTW distance. `time_to_go_p10_s`
        / `_p50_s` /

        `_p90_s` (to the runway threshold) come from the library''s learnt quantile
        model

        (`clustering.eta_model`, `method` "learnt-quantiles") or, without one, from
        the conditioned

        nominal and its build-time residual quantiles. The most probable candidate
        gives the

        top-level fields. Compute-only: nothing is stored.'
      operationId: match_path
      security:
      - HTTPBearer: []
      parameters:
      - name: library_id
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
          title: Library Id
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/MatchIn'
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/MatchOut'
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
  /v1/trajectories/min-fuel:
    post:
      tags:
      - planning
      summary: Minimum-fuel flight of given range within a given time
      description: 'Grevtsov & Dymchenko''s energy-state optimum on openap (eqs. 1-10):
        lambda_t and the top

        of descent meeting the range and the required time (eq. 4), the profile, its
        fuel and the

        reachable window. A required time outside the window is a 422 carrying ``window``.'
      operationId: plan_min_fuel
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/MinFuelIn'
        required: true
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/MinFuelOut'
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
  /v1/schedule/solve:
    post:
      tags:
      - scheduling
      summary: Solve a static landing problem (what-if, benchmarks)
      description: FCFS, CPS or the exact MILP (Beasley et al. 2000) for the given
        aircraft.
      operationId: solve_schedule
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/SolveIn'
        required: true
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SolveOut'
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
  /v1/airports/{icao}:
    put:
      tags:
      - scheduling
      summary: Configure an airport (runways, feeder fixes, separation)
      description: 'Create or replace the configuration; the live schedule is recomputed.
        Without

        `runways` the airport''s runway ends come from the registry data set (OurAirports).'
      operationId: put_airport
      security:
      - HTTPBearer: []
      parameters:
      - name: icao
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z]{4}$
          title: Icao
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/AirportIn'
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/AirportOut'
          headers:
            AMAN-Schedule-Version:
              description: The airport's schedule version that contains this change
                (changes arriving together may share one)
              schema:
                type: integer
          links:
            GetAirport:
              operationId: get_airport
              parameters:
                icao: $request.path.icao
            GetSchedule:
              operationId: get_schedule
              parameters:
                icao: $request.path.icao
            GetRunwaysInUse:
              operationId: get_runways_in_use
              parameters:
                icao: $request.path.icao
            PutRunwaysInUse:
              operationId: put_runways_in_use
              parameters:
                icao: $request.path.icao
            PostSurveillance:
              operationId: post_surveillance
              parameters:
                icao: $request.path.icao
            GetPositions:
              operationId: get_positions
              parameters:
                icao: $request.path.icao
            GetTimeDistanceSvg:
              operationId: get_time_distance_svg
              parameters:
                icao: $request.path.icao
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
        '409':
          description: Conflict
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
    get:
      tags:
      - scheduling
      summary: An airport's configuration
      description: The stored configuration.
      operationId: get_airport
      security:
      - HTTPBearer: []
      parameters:
      - name: icao
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z]{4}$
          title: Icao
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/AirportOut'
        '500':
          description: Internal Server Error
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
  /v1/flights/{callsign}:
    put:
      tags:
      - scheduling
      summary: Register or update a flight (reschedules its airport)
      description: 'Store the flight and store a new schedule version of its airport
        (its STAs at once;

        the plans of the flights whose STAs moved follow: their `plan_note` says `pending:`).'
      operationId: put_flight
      security:
      - HTTPBearer: []
      parameters:
      - name: callsign
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Z0-9]{2,8}$
          title: Callsign
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/FlightPut'
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/FlightOut'
          headers:
            AMAN-Schedule-Version:
              description: The airport's schedule version that contains this change
                (changes arriving together may share one)
              schema:
                type: integer
          links:
            GetFlight:
              operationId: get_flight
              parameters:
                callsign: $request.path.callsign
            GetFlightPlan:
              operationId: get_flight_plan
              parameters:
                callsign: $request.path.callsign
            DeleteFlight:
              operationId: delete_flight
              parameters:
                callsign: $request.path.callsign
            GetSchedule:
              operationId: get_schedule
              parameters:
                icao: $response.body#/airport_icao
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
        '409':
          description: Conflict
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
    get:
      tags:
      - scheduling
      summary: One flight
      description: The stored flight.
      operationId: get_flight
      security:
      - HTTPBearer: []
      parameters:
      - name: callsign
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Z0-9]{2,8}$
          title: Callsign
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/FlightOut'
        '500':
          description: Internal Server Error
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
    delete:
      tags:
      - scheduling
      summary: Remove a flight (reschedules its airport)
      description: Delete the flight and store a new schedule version.
      operationId: delete_flight
      security:
      - HTTPBearer: []
      parameters:
      - name: callsign
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Z0-9]{2,8}$
          title: Callsign
      responses:
        '204':
          description: Successful Response
          headers:
            AMAN-Schedule-Version:
              description: The airport's schedule version that contains this change
                (changes arriving together may share one)
              schema:
                type: integer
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
        '409':
          description: Conflict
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
  /v1/flights:
    get:
      tags:
      - scheduling
      summary: All registered flights
      description: Every flight (optionally of one airport).
      operationId: list_flights
      security:
      - HTTPBearer: []
      parameters:
      - name: airport_icao
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            pattern: ^[A-Za-z]{4}$
          - type: 'null'
          title: Airport Icao
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/FlightList'
          links:
            GetFlight:
              operationId: get_flight
              parameters:
                callsign: $response.body#/items/0/callsign
        '500':
          description: Internal Server Error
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
  /v1/airports/{icao}/schedule:
    get:
      tags:
      - scheduling
      summary: The latest schedule version of an airport
      description: 'Sequence with gate/runway STAs, delay and its absorption, and
        the frozen flag. A plan

        still being flown after a change has `plan` null and a `plan_note` starting
        `pending:`.'
      operationId: get_schedule
      security:
      - HTTPBearer: []
      parameters:
      - name: icao
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z]{4}$
          title: Icao
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ScheduleOut'
        '500':
          description: Internal Server Error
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
  /v1/flights/{callsign}/plan:
    get:
      tags:
      - scheduling
      summary: The 4-D plan that meets the flight's scheduled times
      description: 'The plan of the latest schedule version, in the shape of ``POST
        /v1/plans``.


        It is that of ``POST /v1/plans`` with the flight''s path (``path_id``), its
        entry time plus

        the delay absorbed upstream (path stretch + holding), ``sta`` = its STA at
        the threshold and

        the forecast its window was computed in: flown again from these inputs, which
        the schedule

        version keeps (not the trajectory). 404 when the flight has no plan (not on
        a library path,

        or no plan meets its STA: the schedule entry''s ``plan_note`` says why); 409
        when the library

        or the forecast changed since the version was stored (the next update replans).'
      operationId: get_flight_plan
      security:
      - HTTPBearer: []
      parameters:
      - name: callsign
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Z0-9]{2,8}$
          title: Callsign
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
        '404':
          description: Not Found
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: Conflict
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
  /v1/airports/{icao}/time-distance.svg:
    get:
      tags:
      - scheduling
      summary: Time-distance diagram of the latest schedule (SVG)
      description: One line per flight, blocked intervals shaded.
      operationId: get_time_distance_svg
      security:
      - HTTPBearer: []
      parameters:
      - name: icao
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z]{4}$
          title: Icao
      responses:
        '200':
          description: Successful Response
          content:
            image/svg+xml: {}
        '500':
          description: Internal Server Error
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
  /v1/airports/{icao}/time-distance.png:
    get:
      tags:
      - scheduling
      summary: Time-distance diagram of the latest schedule (PNG)
      description: One line per flight, blocked intervals shaded.
      operationId: get_time_distance_png
      security:
      - HTTPBearer: []
      parameters:
      - name: icao
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z]{4}$
          title: Icao
      responses:
        '200':
          description: Successful Response
          content:
            image/png: {}
        '500':
          description: Internal Server Error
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
  /v1/airports/{icao}/surveillance:
    post:
      tags:
      - scheduling
      summary: Take a batch of position reports (live tracks, flights, ETAs, schedule)
      description: 'Screen the reports (future, outside the radius, out of order,
        duplicate, impossible

        jump: dropped and counted), append the others to the flights'' live tracks,
        add the

        inbound flights inside the radius, update the others and remove those that
        landed, left

        or went silent; predict path, runway and ETA (P50 and 80% interval) from the
        library''s

        paths of the runways in use, and store a new schedule version (freeze rules
        unchanged,

        the batch''s newest report time as "now"). One transaction: a failed batch
        stores nothing.'
      operationId: post_surveillance
      security:
      - HTTPBearer: []
      parameters:
      - name: icao
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z]{4}$
          title: Icao
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/SurveillanceIn'
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SurveillanceOut'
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
        '409':
          description: Conflict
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
  /v1/airports/{icao}/runways-in-use:
    put:
      tags:
      - scheduling
      summary: Change the runways in use (a new schedule version)
      description: The runways arrivals land on from now; an unknown runway is a 422
        naming it.
      operationId: put_runways_in_use
      security:
      - HTTPBearer: []
      parameters:
      - name: icao
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z]{4}$
          title: Icao
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/RunwaysInUseIn'
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RunwaysInUseOut'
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
        '409':
          description: Conflict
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
    get:
      tags:
      - scheduling
      summary: The runways in use
      description: The runways in use (every runway when none was set) and the latest
        schedule version.
      operationId: get_runways_in_use
      security:
      - HTTPBearer: []
      parameters:
      - name: icao
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z]{4}$
          title: Icao
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RunwaysInUseOut'
        '500':
          description: Internal Server Error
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
  /v1/reroutes:
    post:
      tags:
      - fly-around
      summary: Fly-around routes around static and moving no-go areas (GeoJSON in
        and out)
      description: 'Every feasible fly-around route from ``origin`` to ``destination``
        keeping

        ``safety_distance_nm`` from every area (checked exactly on the polygons, moving
        areas where

        they will be), with its length, time and least clearance, and the one chosen
        by

        ``criterion``. Self-intersecting polygons are repaired with shapely ``make_valid``
        (said in

        ``notes``); an origin or destination inside (or within the safety distance
        of) an area, or

        a safety map over the memory bound, is a 422 naming the field. No route: 200
        with

        ``routes: []`` and ``chosen_index: null``. Compute-only: nothing is stored.'
      operationId: create_reroutes
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/RerouteIn'
        required: true
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RerouteOut'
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
  /v1/simulations:
    post:
      tags:
      - trajectories
      summary: Fly a 4-D plan or a synthesised trajectory closed loop in fast time
      description: 'Erzberger & Pecsvaradi (1972) 4-D guidance (control law eqs. 45-50,
        autopilot eqs.

        47-48) flying the reference - a plan request or a synthesis request - with
        Ma''s point-mass

        model (eqs. 9-14, openap forces) through the truth wind (the reference''s
        forecast or

        another stored one, plus a uniform and/or random error), from the initial
        offsets. Returns

        the flown trajectory, the errors against the reference, the arrival-time errors
        at gate

        and threshold, bank/throttle activity and fuel. A reference the aircraft cannot
        fly (bank

        over the limit, airspeed outside the envelope) is a 422 naming the waypoint
        or the plan.

        Compute-only: nothing is stored.'
      operationId: create_simulation
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/SimulationIn'
        required: true
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SimulationOut'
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
  /v1/airports/{icao}/positions:
    get:
      tags:
      - scheduling
      summary: The latest known position of each flight of an airport
      description: 'Each flight''s latest position report, else where its record puts
        it (its `position`,

        feeder fix or path entry at its entry time); `source` says which.'
      operationId: get_positions
      security:
      - HTTPBearer: []
      parameters:
      - name: icao
        in: path
        required: true
        schema:
          type: string
          pattern: ^[A-Za-z]{4}$
          title: Icao
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/PositionList'
        '500':
          description: Internal Server Error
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
    Absorption:
      properties:
        speed_s:
          type: number
          title: Speed S
        path_stretch_s:
          type: number
          title: Path Stretch S
        holding_s:
          type: number
          title: Holding S
      type: object
      required:
      - speed_s
      - path_stretch_s
      - holding_s
      title: Absorption
      description: Where the delay goes [s].
    AdvisoryPartOut:
      properties:
        action:
          type: string
          enum:
          - cruise_speed
          - descent_mach
          - path_stretch
          - holding
          title: Action
        where:
          type: string
          title: Where
          description: Where the action is flown
        time_s:
          type: number
          title: Time S
          description: Delay it absorbs [s]
        fuel_kg:
          type: number
          title: Fuel Kg
          description: 'Its extra fuel [kg] (negative: it saves fuel)'
        mach:
          anyOf:
          - type: number
          - type: 'null'
          title: Mach
        cas_kt:
          anyOf:
          - type: number
          - type: 'null'
          title: Cas Kt
        altitude_ft:
          type: number
          title: Altitude Ft
        distance_nm:
          anyOf:
          - type: number
          - type: 'null'
          title: Distance Nm
          description: 'Path stretch: extra distance [NM]'
      type: object
      required:
      - action
      - where
      - time_s
      - fuel_kg
      - altitude_ft
      title: AdvisoryPartOut
      description: One action of a fuel-priced advisory.
    AirportIn:
      properties:
        runways:
          items:
            $ref: '#/components/schemas/RunwayConfig'
          type: array
          maxItems: 40
          title: Runways
          description: 'The landing runway ends; empty or left out on a PUT: the airport''s
            runway ends from the registry data set (OurAirports, planner.aerodromes)'
        gates:
          items:
            additionalProperties:
              $ref: '#/components/schemas/JsonValue'
            type: object
          type: array
          maxItems: 80
          title: Gates
          description: Gates (merge points / final approach fixes) as kept with the
            configuration; each runway's gate distance is its gate_distance_nm
        feeder_fixes:
          items:
            $ref: '#/components/schemas/FeederFix'
          type: array
          maxItems: 100
          title: Feeder Fixes
        separation:
          type: string
          enum:
          - icao
          - recat_eu
          title: Separation
          default: icao
        path_library_id:
          anyOf:
          - type: string
            pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
            description: 'Id: letters, digits, ''.'', ''_'', ''-'' (up to 64)'
            examples:
            - demo-esgg
          - type: 'null'
          title: Path Library Id
          description: 'Path library whose paths the arrivals fly: flights on one
            of its paths get their ETA windows and plans from the planner (else from
            the flight record)'
        freeze_horizon_s:
          type: number
          maximum: 7200.0
          minimum: 0.0
          title: Freeze Horizon S
          default: 1200.0
        max_path_stretch_s:
          type: number
          maximum: 1800.0
          minimum: 0.0
          title: Max Path Stretch S
          default: 180.0
        gate_spacing_nm:
          type: number
          maximum: 20.0
          exclusiveMinimum: 0.0
          title: Gate Spacing Nm
          default: 5.0
        plan_tolerance_s:
          type: number
          maximum: 30.0
          exclusiveMinimum: 0.0
          title: Plan Tolerance S
          description: '|ETA - STA| the plans of scheduled flights reach [s]'
          default: 1.0
        runways_in_use:
          anyOf:
          - items:
              type: string
              pattern: ^(0[1-9]|[12][0-9]|3[0-6])[LCR]?$
              description: 'Runway designator (ICAO Annex 14): 01-36 and optionally
                L/C/R, e.g. 03'
              examples:
              - '03'
            type: array
            maxItems: 20
          - type: 'null'
          title: Runways In Use
          description: 'Ids of the runways arrivals land on now (null: every runway).
            A planner changes it with PUT /v1/airports/{icao}/runways-in-use; each
            change is a new schedule version. Surveillance-tracked flights are matched
            only to paths of these runways'
        surveillance_radius_nm:
          type: number
          maximum: 300.0
          exclusiveMinimum: 0.0
          title: Surveillance Radius Nm
          description: Surveillance reports farther than this from the airport (the
            mean of its thresholds) are dropped; an inbound flight inside it joins
            the schedule [NM]
          default: 100.0
        track_timeout_s:
          type: number
          maximum: 3600.0
          exclusiveMinimum: 0.0
          title: Track Timeout S
          description: A surveillance-tracked flight without a report for this long
            (of the feed's time) leaves the schedule as lost [s]
          default: 300.0
      type: object
      title: AirportIn
      description: Airport configuration for the live schedule.
    AirportOut:
      properties:
        runways:
          items:
            $ref: '#/components/schemas/RunwayConfig'
          type: array
          maxItems: 40
          title: Runways
          description: 'The landing runway ends; empty or left out on a PUT: the airport''s
            runway ends from the registry data set (OurAirports, planner.aerodromes)'
        gates:
          items:
            additionalProperties:
              $ref: '#/components/schemas/JsonValue'
            type: object
          type: array
          maxItems: 80
          title: Gates
          description: Gates (merge points / final approach fixes) as kept with the
            configuration; each runway's gate distance is its gate_distance_nm
        feeder_fixes:
          items:
            $ref: '#/components/schemas/FeederFix'
          type: array
          maxItems: 100
          title: Feeder Fixes
        separation:
          type: string
          enum:
          - icao
          - recat_eu
          title: Separation
          default: icao
        path_library_id:
          anyOf:
          - type: string
            pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
            description: 'Id: letters, digits, ''.'', ''_'', ''-'' (up to 64)'
            examples:
            - demo-esgg
          - type: 'null'
          title: Path Library Id
          description: 'Path library whose paths the arrivals fly: flights on one
            of its paths get their ETA windows and plans from the planner (else from
            the flight record)'
        freeze_horizon_s:
          type: number
          maximum: 7200.0
          minimum: 0.0
          title: Freeze Horizon S
          default: 1200.0
        max_path_stretch_s:
          type: number
          maximum: 1800.0
          minimum: 0.0
          title: Max Path Stretch S
          default: 180.0
        gate_spacing_nm:
          type: number
          maximum: 20.0
          exclusiveMinimum: 0.0
          title: Gate Spacing Nm
          default: 5.0
        plan_tolerance_s:
          type: number
          maximum: 30.0
          exclusiveMinimum: 0.0
          title: Plan Tolerance S
          description: '|ETA - STA| the plans of scheduled flights reach [s]'
          default: 1.0
        runways_in_use:
          anyOf:
          - items:
              type: string
              pattern: ^(0[1-9]|[12][0-9]|3[0-6])[LCR]?$
              description: 'Runway designator (ICAO Annex 14): 01-36 and optionally
                L/C/R, e.g. 03'
              examples:
              - '03'
            type: array
            maxItems: 20
          - type: 'null'
          title: Runways In Use
          description: 'Ids of the runways arrivals land on now (null: every runway).
            A planner changes it with PUT /v1/airports/{icao}/runways-in-use; each
            change is a new schedule version. Surveillance-tracked flights are matched
            only to paths of these runways'
        surveillance_radius_nm:
          type: number
          maximum: 300.0
          exclusiveMinimum: 0.0
          title: Surveillance Radius Nm
          description: Surveillance reports farther than this from the airport (the
            mean of its thresholds) are dropped; an inbound flight inside it joins
            the schedule [NM]
          default: 100.0
        track_timeout_s:
          type: number
          maximum: 3600.0
          exclusiveMinimum: 0.0
          title: Track Timeout S
          description: A surveillance-tracked flight without a report for this long
            (of the feed's time) leaves the schedule as lost [s]
          default: 300.0
        icao:
          type: string
          title: Icao
      type: object
      required:
      - icao
      title: AirportOut
      description: Stored airport configuration.
    AltitudeRangeFt:
      properties:
        min:
          type: number
          maximum: 60000.0
          minimum: -1500.0
          title: Min
          description: Pressure altitude [ft]
        median:
          type: number
          maximum: 60000.0
          minimum: -1500.0
          title: Median
          description: Pressure altitude [ft]
        max:
          type: number
          maximum: 60000.0
          minimum: -1500.0
          title: Max
          description: Pressure altitude [ft]
      type: object
      required:
      - min
      - median
      - max
      title: AltitudeRangeFt
      description: Altitude range over a flow's members at a waypoint [ft].
    BBoxOut:
      properties:
        lat_min_deg:
          type: number
          title: Lat Min Deg
        lat_max_deg:
          type: number
          title: Lat Max Deg
        lon_min_deg:
          type: number
          title: Lon Min Deg
        lon_max_deg:
          type: number
          title: Lon Max Deg
      type: object
      required:
      - lat_min_deg
      - lat_max_deg
      - lon_min_deg
      - lon_max_deg
      title: BBoxOut
      description: Horizontal extent; ``lon_min_deg > lon_max_deg`` when the grid
        crosses 180 deg.
    Body_ingest_track_file:
      properties:
        file:
          type: string
          format: binary
          contentMediaType: application/octet-stream
          title: File
          description: The track file (any day or days)
        preset:
          type: string
          enum:
          - opensky
          - esgg
          - eidw
          - osn
          title: Preset
          description: Column layout, as for POST /v1/tracks
          default: opensky
      type: object
      required:
      - file
      title: Body_ingest_track_file
    Body_upload_grib:
      properties:
        file:
          type: string
          format: binary
          contentMediaType: application/octet-stream
          title: File
          description: The forecast file
      type: object
      required:
      - file
      title: Body_upload_grib
    Body_upload_tracks:
      properties:
        file:
          type: string
          format: binary
          contentMediaType: application/octet-stream
          title: File
          description: The track file
        preset:
          type: string
          enum:
          - opensky
          - esgg
          - eidw
          - osn
          title: Preset
          description: 'Column layout: `opensky` (the contract''s columns: icao24,
            callsign, timestamp, latitude, longitude, altitude [ft], groundspeed [kt],
            track [deg], vertical_rate [ft/min]), or `esgg` / `eidw` for those real
            files'
          default: opensky
      type: object
      required:
      - file
      title: Body_upload_tracks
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
    Clustering:
      properties:
        method:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9 ._:+/()-]{0,63}$
          title: Method
          description: A short name (letters, digits, spaces)
          default: manual
        n_clusters:
          anyOf:
          - type: integer
            maximum: 200.0
            minimum: 0.0
          - type: 'null'
          title: N Clusters
        silhouette:
          anyOf:
          - type: number
            maximum: 1.0
            minimum: -1.0
          - type: 'null'
          title: Silhouette
        time_model:
          anyOf:
          - $ref: '#/components/schemas/TimeModelDoc'
          - type: 'null'
          description: 'Conditions a matched flight''s time to go on its speed and
            altitude (POST .../match); omitted: the unfitted defaults'
        eta_model:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Eta Model
          description: 'The learnt P10/P50/P90 time-to-go model (radar_analysis.eta_model,
            SI): format, version, features, quantiles, path ids, training report and
            its boosted trees (''ensembles'', base64 arrays), so a GET document PUT
            back keeps it; a model without its trees is dropped'
      additionalProperties: true
      type: object
      title: Clustering
      description: 'How the paths were learnt (``method`` "dtw-ward") or "manual"
        for a hand-made library;

        further keys (silhouettes per k, outlier ids, radius_nm, ...) are kept as
        given.'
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
    CruiseLimitsIn:
      properties:
        mach_min:
          type: number
          exclusiveMaximum: 1.0
          exclusiveMinimum: 0.1
          title: Mach Min
          description: Mach number [-]
          default: 0.5
        mach_max:
          anyOf:
          - type: number
            exclusiveMaximum: 1.0
            exclusiveMinimum: 0.1
            description: Mach number [-]
          - type: 'null'
          title: Mach Max
          description: 'Default: the type''s MMO'
        altitude_min_ft:
          type: number
          maximum: 60000.0
          minimum: -1500.0
          title: Altitude Min Ft
          description: Pressure altitude [ft]
          default: 20000.0
        altitude_max_ft:
          anyOf:
          - type: number
            maximum: 60000.0
            minimum: -1500.0
            description: Pressure altitude [ft]
          - type: 'null'
          title: Altitude Max Ft
          description: 'Default: the type''s ceiling'
      type: object
      title: CruiseLimitsIn
      description: 'Cruise limits (GD eq. 6: h_min1, h_max1 and the Mach range of
        the cruise).'
    DayReportOut:
      properties:
        day:
          type: string
          format: date
          title: Day
          description: The UTC day (ISO date)
        n_rows:
          type: integer
          title: N Rows
          description: Rows read with a time on this day
        n_points:
          type: integer
          title: N Points
          description: Points stored with the day's flights
        n_flights:
          type: integer
          title: N Flights
          description: Flights (a flight key split at time gaps longer than max_gap_s),
            each on the day of its last point, so one landing after midnight keeps
            the evening's points
        n_duplicates_dropped:
          type: integer
          title: N Duplicates Dropped
          description: Rows with a flight and time already stored
        n_impossible_dropped:
          type: integer
          title: N Impossible Dropped
          description: Rows outside the possible ranges (lat/lon, altitude -1,500..60,000
            ft, ground speed 0..800 kt, missing position)
        start:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Start
          description: 'First stored point (UTC); null: no point'
        end:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: End
          description: 'Last stored point (UTC); null: no point'
        sources:
          items:
            type: string
          type: array
          title: Sources
          description: Files read into this day
        track_end:
          anyOf:
          - type: string
          - type: 'null'
          title: Track End
          description: Where the files' tracks end (runway / final)
        airport_icao:
          anyOf:
          - type: string
          - type: 'null'
          title: Airport Icao
        n_arrivals:
          anyOf:
          - type: integer
          - type: 'null'
          title: N Arrivals
          description: Flights landing on a runway of the airport (within 60 NM)
        excluded_by_reason:
          additionalProperties:
            type: integer
          type: object
          title: Excluded By Reason
          description: The other flights by reason (other_airport, stops_short, departure,
            overflight, too_short, go_around, too_few_points); with n_arrivals they
            add up to n_flights
        runways:
          additionalProperties:
            type: integer
          type: object
          title: Runways
          description: Arrivals per landing runway
        max_gap_s:
          type: number
          title: Max Gap S
          description: Time gap that splits a flight key into flights [s]
        ingested_at:
          type: string
          format: date-time
          title: Ingested At
          description: When the day was last written (UTC)
      type: object
      required:
      - day
      - n_rows
      - n_points
      - n_flights
      - n_duplicates_dropped
      - n_impossible_dropped
      - start
      - end
      - sources
      - track_end
      - airport_icao
      - n_arrivals
      - excluded_by_reason
      - runways
      - max_gap_s
      - ingested_at
      title: DayReportOut
      description: 'One stored UTC day: what it holds and what ingestion dropped for
        it.'
    DescentIn:
      properties:
        aircraft_type:
          type: string
          pattern: ^[A-Za-z0-9]{2,4}$
          title: Aircraft Type
          description: ICAO type designator (Doc 8643), e.g. A320
          examples:
          - A320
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
            maximum: 700000.0
            minimum: 1000.0
            description: Aircraft mass [kg]; must lie in the type's OEW..MTOW (default
              90 % of its MLW)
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
            maximum: 86400.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Required Time S
          description: Required time to the end point from now [s]
        distance_to_go_nm:
          anyOf:
          - type: number
            maximum: 12000.0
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
    DroppedCounts:
      properties:
        future:
          type: integer
          title: Future
          description: Time more than 60 s ahead of the server's clock
        outside_radius:
          type: integer
          title: Outside Radius
          description: Farther than the airport's surveillance radius
        out_of_order:
          type: integer
          title: Out Of Order
          description: Older than the flight's newest report
        duplicate:
          type: integer
          title: Duplicate
          description: Same time as a report of the flight already taken
        impossible_jump:
          type: integer
          title: Impossible Jump
          description: A ground speed or climb/descent rate no aircraft has since
            its previous report
      type: object
      required:
      - future
      - outside_radius
      - out_of_order
      - duplicate
      - impossible_jump
      title: DroppedCounts
      description: Reports not taken, by reason.
    EtaPrediction:
      properties:
        path_id:
          type: string
          title: Path Id
          description: The matched path of the airport's library
        runway:
          anyOf:
          - type: string
          - type: 'null'
          title: Runway
          description: The path's runway, when the library labels it
        eta_runway_p50:
          type: string
          format: date-time
          title: Eta Runway P50
          description: Median predicted time at the threshold
        eta_runway_p10:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Eta Runway P10
          description: Lower end of the 80% interval (null when the model gives none)
        eta_runway_p90:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Eta Runway P90
          description: Upper end of the 80% interval (null when the model gives none)
        time_to_go_s:
          type: number
          title: Time To Go S
          description: P50 time to the threshold from `at` [s]
        distance_to_go_nm:
          type: number
          title: Distance To Go Nm
          description: Along the path to the threshold [NM]
        probability:
          anyOf:
          - type: number
          - type: 'null'
          title: Probability
          description: The path's probability among the candidates
        at:
          type: string
          format: date-time
          title: At
          description: Time of the report the prediction was made from
        model:
          type: string
          title: Model
          description: What predicted it
      type: object
      required:
      - path_id
      - runway
      - eta_runway_p50
      - eta_runway_p10
      - eta_runway_p90
      - time_to_go_s
      - distance_to_go_nm
      - probability
      - at
      - model
      title: EtaPrediction
      description: The learnt prediction of a surveillance-tracked flight's landing
        (its latest match).
    EtaWindowOut:
      properties:
        source:
          type: string
          enum:
          - planner
          - flight_record
          - surveillance
          title: Source
          description: 'planner: planner.plan.eta_window on the flight''s path in
            the forecast wind; flight_record: the record''s explicit or default window;
            surveillance: margins around the predicted ETA from the flight''s newest
            position (see `prediction`)'
        path_id:
          anyOf:
          - type: string
          - type: 'null'
          title: Path Id
        path_match:
          anyOf:
          - type: string
            enum:
            - path_id
            - nearest_entry
          - type: 'null'
          title: Path Match
          description: How the flight was tied to its path
        entry_offset_nm:
          anyOf:
          - type: number
          - type: 'null'
          title: Entry Offset Nm
          description: Distance from its position/feeder fix to the path's first waypoint
        wind_source:
          anyOf:
          - type: string
          - type: 'null'
          title: Wind Source
          description: grib:<id> (newest stored forecast covering the flight) or calm
            air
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
        note:
          anyOf:
          - type: string
          - type: 'null'
          title: Note
          description: Why the planner's window was not used, if so
      type: object
      required:
      - source
      - gate_earliest
      - gate_nominal
      - gate_latest
      - runway_earliest
      - runway_nominal
      - runway_latest
      title: EtaWindowOut
      description: The window the scheduler used for a flight, and where it came from.
    Feature:
      properties:
        type:
          type: string
          const: Feature
          title: Type
        geometry:
          additionalProperties: true
          type: object
          title: Geometry
        properties:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Properties
      type: object
      required:
      - type
      - geometry
      title: Feature
      description: 'A GeoJSON Feature: Polygon/MultiPolygon, or Point with ``radius_nm``;
        properties may

        carry ``speed_kt`` and ``track_deg`` (a moving area) and ``name``.'
    FeatureCollection:
      properties:
        type:
          type: string
          const: FeatureCollection
          title: Type
        features:
          items:
            $ref: '#/components/schemas/Feature'
          type: array
          maxItems: 200
          title: Features
      type: object
      required:
      - type
      - features
      title: FeatureCollection
      description: A GeoJSON FeatureCollection of no-go areas.
    FeederFix:
      properties:
        name:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9_-]{0,31}$
          title: Name
          description: Fix name, e.g. ENTRY-SW
          examples:
          - ENTRY-SW
        lat_deg:
          type: number
          maximum: 90.0
          minimum: -90.0
          title: Lat Deg
        lon_deg:
          type: number
          maximum: 180.0
          minimum: -180.0
          title: Lon Deg
        distance_to_threshold_nm:
          type: number
          maximum: 300.0
          exclusiveMinimum: 0.0
          title: Distance To Threshold Nm
          description: Along the path [NM]
        runway:
          anyOf:
          - type: string
            pattern: ^(0[1-9]|[12][0-9]|3[0-6])[LCR]?$
            description: 'Runway designator (ICAO Annex 14): 01-36 and optionally
              L/C/R, e.g. 03'
            examples:
            - '03'
          - type: 'null'
          title: Runway
          description: The runway its flow lands on
      type: object
      required:
      - name
      - lat_deg
      - lon_deg
      - distance_to_threshold_nm
      title: FeederFix
      description: A feeder fix (metering fix) of an arrival flow.
    FlightList:
      properties:
        items:
          items:
            $ref: '#/components/schemas/FlightOut'
          type: array
          title: Items
      type: object
      required:
      - items
      title: FlightList
      description: Collection of flights.
    FlightOut:
      properties:
        airport_icao:
          type: string
          pattern: ^[A-Za-z]{4}$
          title: Airport Icao
          description: ICAO airport code, e.g. ESGG
          examples:
          - ESGG
        aircraft_type:
          type: string
          pattern: ^[A-Za-z0-9]{2,4}$
          title: Aircraft Type
          description: ICAO type designator (Doc 8643), e.g. A320
          examples:
          - A320
        wake_category:
          anyOf:
          - type: string
            pattern: ^[A-Z]{1,2}$
            description: ICAO J/H/M/L or RECAT-EU A..F
            examples:
            - M
          - type: 'null'
          title: Wake Category
        feeder_fix:
          anyOf:
          - type: string
            pattern: ^[A-Za-z0-9][A-Za-z0-9_-]{0,31}$
            description: Fix name, e.g. ENTRY-SW
            examples:
            - ENTRY-SW
          - type: 'null'
          title: Feeder Fix
          description: One of the airport's feeder fixes
        position:
          anyOf:
          - $ref: '#/components/schemas/Position'
          - type: 'null'
          description: Where the flight is at `time` (instead of a feeder fix)
        path_id:
          anyOf:
          - type: string
            pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
            description: 'Id: letters, digits, ''.'', ''_'', ''-'' (up to 64)'
            examples:
            - demo-esgg
          - type: 'null'
          title: Path Id
          description: The path of the airport's library the flight flies (else matched)
        runway:
          anyOf:
          - type: string
            pattern: ^(0[1-9]|[12][0-9]|3[0-6])[LCR]?$
            description: 'Runway designator (ICAO Annex 14): 01-36 and optionally
              L/C/R, e.g. 03'
            examples:
            - '03'
          - type: 'null'
          title: Runway
          description: One of the airport's runways
        eta_feeder:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Eta Feeder
          description: Time at the feeder fix
        time:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Time
          description: Time at `position` (or eta_feeder)
        eta_gate:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Eta Gate
          description: Not before the entry time
        eta_runway:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Eta Runway
          description: Not before eta_gate (nor the entry time)
        gate_earliest:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Gate Earliest
          description: Not before the entry time
        gate_latest:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Gate Latest
          description: Not before gate_earliest
        final_groundspeed_kt:
          anyOf:
          - type: number
            maximum: 300.0
            minimum: 30.0
          - type: 'null'
          title: Final Groundspeed Kt
          description: Final-approach ground speed [kt]; default per category
        callsign:
          type: string
          title: Callsign
      type: object
      required:
      - airport_icao
      - aircraft_type
      - callsign
      title: FlightOut
      description: A stored flight.
      examples:
      - aircraft_type: A320
        airport_icao: ESGG
        eta_feeder: '2019-04-10T08:00:00Z'
        feeder_fix: ENTRY-SW
    FlightPosition:
      properties:
        callsign:
          type: string
          title: Callsign
        lat_deg:
          type: number
          title: Lat Deg
        lon_deg:
          type: number
          title: Lon Deg
        time:
          type: string
          format: date-time
          title: Time
          description: When it was there
        altitude_ft:
          anyOf:
          - type: number
          - type: 'null'
          title: Altitude Ft
        groundspeed_kt:
          anyOf:
          - type: number
          - type: 'null'
          title: Groundspeed Kt
        track_deg:
          anyOf:
          - type: number
          - type: 'null'
          title: Track Deg
        source:
          type: string
          enum:
          - surveillance
          - flight_record
          - feeder_fix
          - path_entry
          title: Source
          description: 'surveillance: the latest position report; flight_record: the
            `position` of its PUT; feeder_fix: its feeder fix at `eta_feeder`; path_entry:
            the first waypoint of its `path_id` at `eta_feeder`'
      type: object
      required:
      - callsign
      - lat_deg
      - lon_deg
      - time
      - source
      title: FlightPosition
      description: Where a flight of the airport was last known to be.
    FlightPut:
      properties:
        airport_icao:
          type: string
          pattern: ^[A-Za-z]{4}$
          title: Airport Icao
          description: ICAO airport code, e.g. ESGG
          examples:
          - ESGG
        aircraft_type:
          type: string
          pattern: ^[A-Za-z0-9]{2,4}$
          title: Aircraft Type
          description: ICAO type designator (Doc 8643), e.g. A320
          examples:
          - A320
        wake_category:
          anyOf:
          - type: string
            pattern: ^[A-Z]{1,2}$
            description: ICAO J/H/M/L or RECAT-EU A..F
            examples:
            - M
          - type: 'null'
          title: Wake Category
        feeder_fix:
          anyOf:
          - type: string
            pattern: ^[A-Za-z0-9][A-Za-z0-9_-]{0,31}$
            description: Fix name, e.g. ENTRY-SW
            examples:
            - ENTRY-SW
          - type: 'null'
          title: Feeder Fix
          description: One of the airport's feeder fixes
        position:
          anyOf:
          - $ref: '#/components/schemas/Position'
          - type: 'null'
          description: Where the flight is at `time` (instead of a feeder fix)
        path_id:
          anyOf:
          - type: string
            pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
            description: 'Id: letters, digits, ''.'', ''_'', ''-'' (up to 64)'
            examples:
            - demo-esgg
          - type: 'null'
          title: Path Id
          description: The path of the airport's library the flight flies (else matched)
        runway:
          anyOf:
          - type: string
            pattern: ^(0[1-9]|[12][0-9]|3[0-6])[LCR]?$
            description: 'Runway designator (ICAO Annex 14): 01-36 and optionally
              L/C/R, e.g. 03'
            examples:
            - '03'
          - type: 'null'
          title: Runway
          description: One of the airport's runways
        eta_feeder:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Eta Feeder
          description: Time at the feeder fix
        time:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Time
          description: Time at `position` (or eta_feeder)
        eta_gate:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Eta Gate
          description: Not before the entry time
        eta_runway:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Eta Runway
          description: Not before eta_gate (nor the entry time)
        gate_earliest:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Gate Earliest
          description: Not before the entry time
        gate_latest:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Gate Latest
          description: Not before gate_earliest
        final_groundspeed_kt:
          anyOf:
          - type: number
            maximum: 300.0
            minimum: 30.0
          - type: 'null'
          title: Final Groundspeed Kt
          description: Final-approach ground speed [kt]; default per category
      type: object
      required:
      - airport_icao
      - aircraft_type
      title: FlightPut
      description: 'The body of ``PUT /v1/flights/{callsign}``: a flight record whose
        instants are in time

        order (entry, then gate, then runway; the gate window after the entry), its
        runway and

        feeder fix among the airport''s (checked against the configuration when it
        is stored).'
      examples:
      - aircraft_type: A320
        airport_icao: ESGG
        eta_feeder: '2019-04-10T08:00:00Z'
        feeder_fix: ENTRY-SW
    FlyAroundIn:
      properties:
        safety_distance_nm:
          type: number
          maximum: 100.0
          minimum: 0.5
          title: Safety Distance Nm
          description: Least distance from every area [NM]
          default: 5.0
        corridor_width_nm:
          type: number
          maximum: 100.0
          minimum: 0.0
          title: Corridor Width Nm
          description: Corridor beyond the safety line for the waypoints [NM]
          default: 3.0
        grid_step_nm:
          type: number
          maximum: 50.0
          minimum: 0.1
          title: Grid Step Nm
          description: Safety-map grid step [NM]; a map over the node limit is a 422
            naming it
          default: 1.0
      type: object
      title: FlyAroundIn
      description: How paths are rerouted around ``no_go_areas`` (planner.flyaround).
    GribList:
      properties:
        items:
          items:
            $ref: '#/components/schemas/GribOut'
          type: array
          title: Items
      type: object
      required:
      - items
      title: GribList
      description: Stored forecast files, newest first.
    GribOut:
      properties:
        id:
          type: string
          title: Id
        sha256:
          type: string
          title: Sha256
        filename:
          type: string
          title: Filename
        variables:
          items:
            type: string
          type: array
          title: Variables
          description: 'CF short names held: u, v and maybe t, z'
        pressure_levels_hpa:
          items:
            type: number
          type: array
          title: Pressure Levels Hpa
          description: Isobaric levels used, bottom up [hPa]
        valid_times:
          items:
            type: string
            format: date-time
          type: array
          title: Valid Times
        time_range:
          prefixItems:
          - type: string
            format: date-time
          - type: string
            format: date-time
          type: array
          maxItems: 2
          minItems: 2
          title: Time Range
          description: 'Interval in which queries are accepted (a one-time file: ±3
            h)'
        bbox:
          $ref: '#/components/schemas/BBoxOut'
        grid_type:
          type: string
          title: Grid Type
          description: regular_ll, regular_gg or lambert
        grid_shape:
          prefixItems:
          - type: integer
          - type: integer
          type: array
          maxItems: 2
          minItems: 2
          title: Grid Shape
          description: (ny, nx) nodes
        vertical_coordinate:
          type: string
          enum:
          - geopotential
          - pressure
          title: Vertical Coordinate
          description: 'What altitude_ft is interpolated on: geopotential height (when
            the file holds z or gh) or ISA pressure altitude'
        notes:
          items:
            type: string
          type: array
          title: Notes
          description: What was chosen while decoding, and why
        created_at:
          type: string
          format: date-time
          title: Created At
      type: object
      required:
      - id
      - sha256
      - filename
      - variables
      - pressure_levels_hpa
      - valid_times
      - time_range
      - bbox
      - grid_type
      - grid_shape
      - vertical_coordinate
      - notes
      - created_at
      title: GribOut
      description: A stored forecast file and what it holds.
    GroundspeedRangeKt:
      properties:
        min:
          type: number
          maximum: 1000.0
          minimum: 0.0
          title: Min
          description: Ground speed [kt]
        median:
          type: number
          maximum: 1000.0
          minimum: 0.0
          title: Median
          description: Ground speed [kt]
        max:
          type: number
          maximum: 1000.0
          minimum: 0.0
          title: Max
          description: Ground speed [kt]
      type: object
      required:
      - min
      - median
      - max
      title: GroundspeedRangeKt
      description: Ground-speed range over a flow's members at a waypoint [kt].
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
    IngestionReport:
      properties:
        n_rows:
          type: integer
          title: N Rows
          description: Rows read from the file
        n_duplicates_dropped:
          type: integer
          title: N Duplicates Dropped
          description: Rows with a flight and time already seen
        n_impossible_dropped:
          type: integer
          title: N Impossible Dropped
          description: Points outside the possible ranges (lat/lon, altitude -1,500..60,000
            ft, ground speed 0..800 kt, missing position or time)
      type: object
      required:
      - n_rows
      - n_duplicates_dropped
      - n_impossible_dropped
      title: IngestionReport
      description: What ingestion read and dropped.
    JobAccepted:
      properties:
        job_id:
          type: string
          title: Job Id
      type: object
      required:
      - job_id
      title: JobAccepted
      description: A job was queued; poll ``GET /v1/jobs/{job_id}``.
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
          description: Why it failed; while queued again, why its previous attempt
            was cut off
        attempts:
          type: integer
          minimum: 0.0
          title: Attempts
          description: 'Attempts started: a job whose replica died is run again by
            another (AMAN_JOB_MAX_ATTEMPTS at most)'
          default: 0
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
    JsonValue: {}
    Landing:
      properties:
        id:
          type: string
          title: Id
        runway:
          type: integer
          title: Runway
        time_s:
          type: number
          title: Time S
      type: object
      required:
      - id
      - runway
      - time_s
      title: Landing
      description: Assigned landing.
    LatLon:
      properties:
        lat_deg:
          type: number
          maximum: 90.0
          minimum: -90.0
          title: Lat Deg
          description: Latitude [deg]
        lon_deg:
          type: number
          maximum: 180.0
          minimum: -180.0
          title: Lon Deg
          description: Longitude [deg]
      type: object
      required:
      - lat_deg
      - lon_deg
      title: LatLon
      description: A position [deg WGS-84].
    LineString:
      properties:
        type:
          type: string
          const: LineString
          title: Type
          default: LineString
        coordinates:
          items:
            prefixItems:
            - type: number
            - type: number
            type: array
            maxItems: 2
            minItems: 2
          type: array
          title: Coordinates
      type: object
      required:
      - coordinates
      title: LineString
      description: 'A GeoJSON LineString: ``[lon_deg, lat_deg]`` positions (RFC 7946
        order).'
    MatchCandidateOut:
      properties:
        path_id:
          type: string
          title: Path Id
        runway:
          anyOf:
          - type: string
          - type: 'null'
          title: Runway
          description: The runway the path's members landed on
        probability:
          type: number
          title: Probability
          description: Probability the flight is on this path (the candidates' sum
            to 1)
        distance_nm:
          type: number
          title: Distance Nm
          description: DTW match distance, RMS per query point [NM]
        distance_to_go_nm:
          type: number
          title: Distance To Go Nm
          description: From the flight's last point to the path end [NM]
        nominal_time_to_go_s:
          type: number
          title: Nominal Time To Go S
          description: The path's nominal profile alone (members' median time from
            there) [s]
        time_to_go_s:
          type: number
          title: Time To Go S
          description: Conditioned on the flight's speed ratio and altitude excess
            by the library's time model (clustering.time_model) [s]; equals the nominal
            time on a path without a profile
        time_to_go_p10_s:
          type: number
          title: Time To Go P10 S
          description: 10th percentile of the time to go to the runway threshold [s]
        time_to_go_p50_s:
          type: number
          title: Time To Go P50 S
          description: Median (P50) time to go to the runway threshold [s]
        time_to_go_p90_s:
          type: number
          title: Time To Go P90 S
          description: 90th percentile of the time to go to the runway threshold [s]
        speed_ratio:
          type: number
          title: Speed Ratio
          description: The flight's calibrated airspeed over the flow's at the same
            place, over the track's last speed_window_s (1 when unknown), clipped
            to the model's limits
        altitude_excess_ft:
          type: number
          title: Altitude Excess Ft
          description: The last point's altitude above the path's median altitude
            there [ft]
      type: object
      required:
      - path_id
      - runway
      - probability
      - distance_nm
      - distance_to_go_nm
      - nominal_time_to_go_s
      - time_to_go_s
      - time_to_go_p10_s
      - time_to_go_p50_s
      - time_to_go_p90_s
      - speed_ratio
      - altitude_excess_ft
      title: MatchCandidateOut
      description: One path's match.
    MatchIn:
      properties:
        points:
          items:
            $ref: '#/components/schemas/TrackPoint'
          type: array
          maxItems: 20000
          minItems: 2
          title: Points
        runways_in_use:
          anyOf:
          - items:
              type: string
              pattern: ^(0[1-9]|[12][0-9]|3[0-6])[LCR]?$
              description: 'Runway designator (ICAO Annex 14): 01-36 and optionally
                L/C/R, e.g. 03'
              examples:
              - '03'
            type: array
            maxItems: 20
          - type: 'null'
          title: Runways In Use
          description: 'Only paths landing on these runways are candidates (e.g. [''03'']);
            an unknown runway is a 422 naming it. Omitted or empty: every path'
      type: object
      required:
      - points
      title: MatchIn
      description: A live flight's track so far, in time order (at least two points).
      examples:
      - points:
        - altitude_ft: 25574
          groundspeed_kt: 380
          lat_deg: 58.52414
          lon_deg: 13.30212
          time: '2019-04-10T19:29:55Z'
        - altitude_ft: 24947
          groundspeed_kt: 382
          lat_deg: 58.47735
          lon_deg: 13.22522
          time: '2019-04-10T19:30:30Z'
        - altitude_ft: 24373
          groundspeed_kt: 379
          lat_deg: 58.42959
          lon_deg: 13.15185
          time: '2019-04-10T19:31:05Z'
        - altitude_ft: 23773
          groundspeed_kt: 368
          lat_deg: 58.38236
          lon_deg: 13.0799
          time: '2019-04-10T19:31:40Z'
        - altitude_ft: 23199
          groundspeed_kt: 365
          lat_deg: 58.336
          lon_deg: 13.009
          time: '2019-04-10T19:32:15Z'
        - altitude_ft: 22624
          groundspeed_kt: 361
          lat_deg: 58.29009
          lon_deg: 12.93922
          time: '2019-04-10T19:32:50Z'
        - altitude_ft: 22047
          groundspeed_kt: 362
          lat_deg: 58.24461
          lon_deg: 12.86996
          time: '2019-04-10T19:33:25Z'
    MatchOut:
      properties:
        path_id:
          type: string
          title: Path Id
        runway:
          anyOf:
          - type: string
          - type: 'null'
          title: Runway
          description: The runway the path's members landed on
        probability:
          type: number
          title: Probability
          description: Probability the flight is on this path (the candidates' sum
            to 1)
        distance_nm:
          type: number
          title: Distance Nm
          description: DTW match distance, RMS per query point [NM]
        distance_to_go_nm:
          type: number
          title: Distance To Go Nm
          description: From the flight's last point to the path end [NM]
        nominal_time_to_go_s:
          type: number
          title: Nominal Time To Go S
          description: The path's nominal profile alone (members' median time from
            there) [s]
        time_to_go_s:
          type: number
          title: Time To Go S
          description: Conditioned on the flight's speed ratio and altitude excess
            by the library's time model (clustering.time_model) [s]; equals the nominal
            time on a path without a profile
        eta_path_end:
          type: string
          format: date-time
          title: Eta Path End
          description: 'Last point''s time plus time_to_go_s: arrival at the path''s
            end (UTC)'
        time_to_go_p10_s:
          type: number
          title: Time To Go P10 S
          description: 10th percentile of the time to go to the runway threshold [s]
        time_to_go_p50_s:
          type: number
          title: Time To Go P50 S
          description: Median (P50) time to go to the runway threshold [s]
        time_to_go_p90_s:
          type: number
          title: Time To Go P90 S
          description: 90th percentile of the time to go to the runway threshold [s]
        eta_p10:
          type: string
          format: date-time
          title: Eta P10
          description: Last point's time plus time_to_go_p10_s (UTC)
        eta_p50:
          type: string
          format: date-time
          title: Eta P50
          description: Last point's time plus time_to_go_p50_s (UTC)
        eta_p90:
          type: string
          format: date-time
          title: Eta P90
          description: Last point's time plus time_to_go_p90_s (UTC)
        method:
          type: string
          enum:
          - learnt-quantiles
          - conditioned-nominal
          title: Method
          description: 'learnt-quantiles: the library''s learnt model (clustering.eta_model)
            gave P10/P50/P90; conditioned-nominal: the library has none, the conditioned
            nominal with its build-time residual quantiles did'
        runways_considered:
          items:
            type: string
          type: array
          title: Runways Considered
          description: Runways whose paths were candidates (the runways in use, else
            all)
        speed_ratio:
          type: number
          title: Speed Ratio
          description: The flight's calibrated airspeed over the flow's at the same
            place, over the track's last speed_window_s (1 when unknown), clipped
            to the model's limits
        altitude_excess_ft:
          type: number
          title: Altitude Excess Ft
          description: The last point's altitude above the path's median altitude
            there [ft]
        candidates:
          items:
            $ref: '#/components/schemas/MatchCandidateOut'
          type: array
          title: Candidates
      type: object
      required:
      - path_id
      - runway
      - probability
      - distance_nm
      - distance_to_go_nm
      - nominal_time_to_go_s
      - time_to_go_s
      - eta_path_end
      - time_to_go_p10_s
      - time_to_go_p50_s
      - time_to_go_p90_s
      - eta_p10
      - eta_p50
      - eta_p90
      - method
      - runways_considered
      - speed_ratio
      - altitude_excess_ft
      - candidates
      title: MatchOut
      description: The most probable path (and its runway) and every candidate, most
        probable first.
    MinFuelIn:
      properties:
        aircraft_type:
          type: string
          pattern: ^[A-Za-z0-9]{2,4}$
          title: Aircraft Type
          description: ICAO type designator (Doc 8643), e.g. A320
          examples:
          - A320
        mass_kg:
          anyOf:
          - type: number
            maximum: 700000.0
            minimum: 1000.0
            description: Aircraft mass [kg]; must lie in the type's OEW..MTOW (default
              90 % of its MLW)
          - type: 'null'
          title: Mass Kg
          description: Initial mass; default 80 % of MTOW
        range_nm:
          anyOf:
          - type: number
            maximum: 4000.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Range Nm
        route:
          anyOf:
          - items:
              $ref: '#/components/schemas/RoutePointIn'
            type: array
            maxItems: 200
            minItems: 2
          - type: 'null'
          title: Route
        track_deg:
          type: number
          maximum: 360.0
          minimum: 0.0
          title: Track Deg
          description: Track of a range-only flight
          default: 0.0
        initial_altitude_ft:
          type: number
          maximum: 60000.0
          minimum: -1500.0
          title: Initial Altitude Ft
          description: Pressure altitude [ft]
          default: 1500.0
        initial_cas_kt:
          type: number
          maximum: 400.0
          minimum: 100.0
          title: Initial Cas Kt
          default: 180.0
        final_altitude_ft:
          type: number
          maximum: 60000.0
          minimum: -1500.0
          title: Final Altitude Ft
          description: Pressure altitude [ft]
          default: 1500.0
        final_cas_kt:
          type: number
          maximum: 400.0
          minimum: 100.0
          title: Final Cas Kt
          default: 180.0
        cruise:
          $ref: '#/components/schemas/CruiseLimitsIn'
        required_time_s:
          anyOf:
          - type: number
            maximum: 86400.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Required Time S
        lambda_t_kg_s:
          anyOf:
          - type: number
            maximum: 50.0
            minimum: -50.0
          - type: 'null'
          title: Lambda T Kg S
          description: Time price [kg/s] (GD's lambda_t, lambda_m = -1)
        wind:
          anyOf:
          - $ref: '#/components/schemas/UniformWindIn'
          - type: 'null'
        grib_id:
          anyOf:
          - type: string
            pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
            description: 'Id: letters, digits, ''.'', ''_'', ''-'' (up to 64)'
            examples:
            - demo-esgg
          - type: 'null'
          title: Grib Id
          description: Stored forecast for the wind along `route`
        departure_time:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Departure Time
          description: For `grib_id`
      type: object
      required:
      - aircraft_type
      title: MinFuelIn
      description: 'A minimum-fuel flight of given range within a given time (Grevtsov
        & Dymchenko §2).


        Give ``range_nm`` (with ``track_deg`` for a wind) or a ``route``; at most
        one of

        ``required_time_s`` and ``lambda_t_kg_s`` (neither: no time constraint, lambda_t
        = 0).

        The wind is ``wind`` (uniform) or the stored forecast ``grib_id`` at ``departure_time``

        along the ``route``.'
      examples:
      - aircraft_type: A320
        mass_kg: 65000
        range_nm: 540
        required_time_s: 4800
    MinFuelOut:
      properties:
        aircraft_type:
          type: string
          title: Aircraft Type
        model:
          type: string
          title: Model
          description: openap type whose data were used
        mass_kg:
          type: number
          title: Mass Kg
        range_nm:
          type: number
          title: Range Nm
        fuel_kg:
          type: number
          title: Fuel Kg
        time_s:
          type: number
          title: Time S
        time_error_s:
          type: number
          title: Time Error S
          description: What the time closure could not meet [s]
        lambda_t_kg_s:
          type: number
          title: Lambda T Kg S
          description: Time price (GD lambda_t) [kg/s]
        lambda_x_kg_per_m:
          type: number
          title: Lambda X Kg Per M
          description: Range price (GD lambda_x, eq. 10) [kg/m]
        climb:
          $ref: '#/components/schemas/PhaseOut'
        cruise:
          $ref: '#/components/schemas/PhaseOut'
        descent:
          $ref: '#/components/schemas/PhaseOut'
        top_of_climb_nm:
          type: number
          title: Top Of Climb Nm
        top_of_descent_nm:
          type: number
          title: Top Of Descent Nm
        cruise_altitude_ft:
          type: number
          title: Cruise Altitude Ft
        cruise_mach:
          type: number
          title: Cruise Mach
        cruise_tas_kt:
          type: number
          title: Cruise Tas Kt
        window:
          $ref: '#/components/schemas/app__schemas__fuel__WindowOut'
        profile:
          items:
            $ref: '#/components/schemas/ProfilePointOut'
          type: array
          title: Profile
      type: object
      required:
      - aircraft_type
      - model
      - mass_kg
      - range_nm
      - fuel_kg
      - time_s
      - time_error_s
      - lambda_t_kg_s
      - lambda_x_kg_per_m
      - climb
      - cruise
      - descent
      - top_of_climb_nm
      - top_of_descent_nm
      - cruise_altitude_ft
      - cruise_mach
      - cruise_tas_kt
      - window
      - profile
      title: MinFuelOut
      description: 'The minimum-fuel flight: fuel, time, the prices, the window and
        the profile.'
    OffsetIn:
      properties:
        along_ft:
          type: number
          maximum: 30000.0
          minimum: -30000.0
          title: Along Ft
          description: Ahead of the reference
          default: 0.0
        cross_ft:
          type: number
          maximum: 30000.0
          minimum: -30000.0
          title: Cross Ft
          description: Right of the reference
          default: 0.0
        heading_deg:
          type: number
          maximum: 90.0
          minimum: -90.0
          title: Heading Deg
          description: Right of the reference
          default: 0.0
        altitude_ft:
          type: number
          maximum: 5000.0
          minimum: -5000.0
          title: Altitude Ft
          default: 0.0
        airspeed_kt:
          type: number
          maximum: 100.0
          minimum: -100.0
          title: Airspeed Kt
          default: 0.0
      type: object
      title: OffsetIn
      description: Initial errors against the reference (E72 Fig. 9's initial conditions).
    PathFeature:
      properties:
        type:
          type: string
          const: Feature
          title: Type
          default: Feature
        id:
          type: string
          title: Id
        geometry:
          $ref: '#/components/schemas/LineString'
        properties:
          additionalProperties: true
          type: object
          title: Properties
      type: object
      required:
      - id
      - geometry
      - properties
      title: PathFeature
      description: One path as a GeoJSON Feature; its properties carry the aviation-unit
        attributes.
    PathFeatureCollection:
      properties:
        type:
          type: string
          const: FeatureCollection
          title: Type
          default: FeatureCollection
        features:
          items:
            $ref: '#/components/schemas/PathFeature'
          type: array
          title: Features
      type: object
      required:
      - features
      title: PathFeatureCollection
      description: The library's paths as GeoJSON (``application/geo+json``).
    PathIn:
      properties:
        id:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
          title: Id
          description: Path id, e.g. 'P1'
        n_tracks:
          type: integer
          maximum: 200000.0
          minimum: 0.0
          title: N Tracks
          description: Tracks (flights) in the flow's cluster
          default: 0
        distance_nm:
          anyOf:
          - type: number
            maximum: 2000.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Distance Nm
          description: 'Along-path length [NM]; omitted: from the waypoints'
        nominal_time_s:
          anyOf:
          - type: number
            maximum: 172800.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Nominal Time S
          description: 'Nominal time to fly the path [s]; omitted: from the speed
            profile, else from the waypoints'' median ground speeds'
        runway:
          anyOf:
          - type: string
            pattern: ^(0[1-9]|[12][0-9]|3[0-6])[LCR]?$
            description: 'Runway designator (ICAO Annex 14): 01-36 and optionally
              L/C/R, e.g. 03'
            examples:
            - '03'
          - type: 'null'
          title: Runway
        member_ids:
          items:
            type: string
            maxLength: 64
            minLength: 1
            description: Flight id of the track set
          type: array
          maxItems: 200000
          title: Member Ids
          description: Flights of the cluster
        waypoints:
          items:
            $ref: '#/components/schemas/WaypointDoc'
          type: array
          maxItems: 1000
          minItems: 2
          title: Waypoints
        speed_profile:
          anyOf:
          - items:
              $ref: '#/components/schemas/SpeedProfilePoint'
            type: array
            maxItems: 1000
            minItems: 2
          - type: 'null'
          title: Speed Profile
          description: Nominal ground speed against distance to go (distance strictly
            decreasing to 0, time to go decreasing to 0)
      type: object
      required:
      - id
      - waypoints
      title: PathIn
      description: One flow's path as given on PUT (derived fields optional).
    PathLibraryBuildIn:
      properties:
        track_set_id:
          anyOf:
          - type: string
            pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
            description: 'Id: letters, digits, ''.'', ''_'', ''-'' (up to 64)'
            examples:
            - demo-esgg
          - type: 'null'
          title: Track Set Id
          description: A track set from POST /v1/tracks
        track_store:
          anyOf:
          - $ref: '#/components/schemas/TrackStoreRange'
          - type: 'null'
          description: Learn from these UTC days of the airport's track store (POST
            /v1/track-store/{airport_icao}; GET .../days lists them)
        airport_icao:
          type: string
          pattern: ^[A-Za-z]{4}$
          title: Airport Icao
          description: ICAO airport code, e.g. ESGG
          examples:
          - ESGG
        runway:
          anyOf:
          - type: string
            pattern: ^(0[1-9]|[12][0-9]|3[0-6])[LCR]?$
            description: 'Runway designator (ICAO Annex 14): 01-36 and optionally
              L/C/R, e.g. 03'
            examples:
            - '03'
          - type: 'null'
          title: Runway
          description: 'Learn only from the arrivals that landed on this runway (omitted:
            every runway; each path carries the runway its members landed on)'
        track_end:
          anyOf:
          - type: string
            enum:
            - runway
            - final
          - type: 'null'
          title: Track End
          description: 'Where the data''s tracks end: ''runway'' (touchdown) or ''final''
            (cut on final approach by construction; the runway is found from the final
            course and the threshold ahead). Omitted: as the track set''s preset declares
            (esgg: final), else runway'
        include_go_arounds:
          type: boolean
          title: Include Go Arounds
          description: Learn from flights flagged as go-arounds too (their final landing)
          default: false
        learn_eta_model:
          type: boolean
          title: Learn Eta Model
          description: Fit the learnt P10/P50/P90 time-to-go model (clustering.eta_model)
          default: true
        radius_nm:
          type: number
          maximum: 300.0
          exclusiveMinimum: 0.0
          title: Radius Nm
          description: Crop each arrival to this distance from the airport [NM]
          default: 60.0
        n_clusters:
          anyOf:
          - type: integer
            maximum: 50.0
            minimum: 1.0
          - type: 'null'
          title: N Clusters
          description: 'Number of flows; omitted: chosen by silhouette'
        dtw_window_fraction:
          anyOf:
          - type: number
            maximum: 1.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Dtw Window Fraction
          description: Sakoe–Chiba window as a fraction of the resampled length
          default: 0.1
        resample_points:
          type: integer
          maximum: 1000.0
          minimum: 10.0
          title: Resample Points
          description: Points per resampled track
          default: 100
        min_cluster_size:
          type: integer
          maximum: 1000.0
          minimum: 1.0
          title: Min Cluster Size
          description: Smaller clusters are outliers, not paths
          default: 3
      type: object
      required:
      - airport_icao
      title: PathLibraryBuildIn
      description: 'Learn an airport''s approach paths from a stored track set, or
        from a range of days of

        the airport''s track store (runs as a job). Exactly one of ``track_set_id``
        and

        ``track_store`` is given.'
      examples:
      - airport_icao: ESGG
        track_set_id: demo-esgg-tracks
    PathLibraryIn:
      properties:
        id:
          anyOf:
          - type: string
            pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
            description: Path-library id (letters, digits, '.', '_', '-')
          - type: 'null'
          title: Id
          description: If given, must equal the id in the path
        airport_icao:
          type: string
          pattern: ^[A-Za-z]{4}$
          title: Airport Icao
          description: ICAO airport code, e.g. ESGG
          examples:
          - ESGG
        runway:
          anyOf:
          - type: string
            pattern: ^(0[1-9]|[12][0-9]|3[0-6])[LCR]?$
            description: 'Runway designator (ICAO Annex 14): 01-36 and optionally
              L/C/R, e.g. 03'
            examples:
            - '03'
          - type: 'null'
          title: Runway
        clustering:
          $ref: '#/components/schemas/Clustering'
        paths:
          items:
            $ref: '#/components/schemas/PathIn'
          type: array
          maxItems: 200
          minItems: 1
          title: Paths
      type: object
      required:
      - airport_icao
      - paths
      title: PathLibraryIn
      description: A whole path library as PUT by hand or imported (the shape GET
        returns).
      examples:
      - airport_icao: ESGG
        clustering:
          method: manual
        paths:
        - id: SW
          n_tracks: 25
          waypoints:
          - altitude_ft:
              max: 13297
              median: 10049
              min: 9275
            groundspeed_kt:
              max: 398
              median: 291
              min: 253
            lat_deg: 57.1481
            lon_deg: 11.6486
          - altitude_ft:
              max: 6798
              median: 5777
              min: 4407
            groundspeed_kt:
              max: 353
              median: 250
              min: 189
            lat_deg: 57.3405
            lon_deg: 11.9895
            name: GG717
          - altitude_ft:
              max: 4323
              median: 3586
              min: 2697
            groundspeed_kt:
              max: 338
              median: 240
              min: 169
            lat_deg: 57.4813
            lon_deg: 12.1155
    PathLibraryList:
      properties:
        items:
          items:
            $ref: '#/components/schemas/PathLibrarySummary'
          type: array
          title: Items
      type: object
      required:
      - items
      title: PathLibraryList
      description: Stored path libraries, newest first.
    PathLibraryOut:
      properties:
        id:
          type: string
          title: Id
        airport_icao:
          type: string
          title: Airport Icao
        runway:
          anyOf:
          - type: string
          - type: 'null'
          title: Runway
          description: Set when all the library's paths share one
        runways:
          items:
            $ref: '#/components/schemas/RunwayShare'
          type: array
          title: Runways
          description: The runways the library's arrivals landed on, with their share
        clustering:
          $ref: '#/components/schemas/Clustering'
        paths:
          items:
            $ref: '#/components/schemas/PathOut'
          type: array
          title: Paths
        source_job_id:
          anyOf:
          - type: string
          - type: 'null'
          title: Source Job Id
          description: The job that learnt it, if any
        created_at:
          type: string
          format: date-time
          title: Created At
        updated_at:
          type: string
          format: date-time
          title: Updated At
      type: object
      required:
      - id
      - airport_icao
      - runways
      - clustering
      - paths
      - created_at
      - updated_at
      title: PathLibraryOut
      description: A stored path library in aviation units.
    PathLibrarySummary:
      properties:
        id:
          type: string
          title: Id
        airport_icao:
          type: string
          title: Airport Icao
        runway:
          anyOf:
          - type: string
          - type: 'null'
          title: Runway
        runways:
          items:
            type: string
          type: array
          title: Runways
          description: Runways its paths land on
        method:
          anyOf:
          - type: string
          - type: 'null'
          title: Method
        n_paths:
          type: integer
          title: N Paths
        path_ids:
          items:
            type: string
          type: array
          title: Path Ids
        n_tracks:
          type: integer
          title: N Tracks
          description: Tracks over all paths (outliers excluded)
        source_job_id:
          anyOf:
          - type: string
          - type: 'null'
          title: Source Job Id
        created_at:
          type: string
          format: date-time
          title: Created At
        updated_at:
          type: string
          format: date-time
          title: Updated At
      type: object
      required:
      - id
      - airport_icao
      - n_paths
      - path_ids
      - n_tracks
      - created_at
      - updated_at
      title: PathLibrarySummary
      description: One library in the collection (without its paths' geometry).
    PathOut:
      properties:
        id:
          type: string
          title: Id
        n_tracks:
          type: integer
          title: N Tracks
          description: Tracks (flights) in the flow's cluster
        distance_nm:
          type: number
          title: Distance Nm
          description: Along-path length from the first waypoint [NM]
        nominal_time_s:
          type: number
          title: Nominal Time S
          description: Time to fly the path on its speed profile [s]
        runway:
          anyOf:
          - type: string
          - type: 'null'
          title: Runway
        member_ids:
          items:
            type: string
          type: array
          title: Member Ids
          description: Flights of the cluster
        waypoints:
          items:
            $ref: '#/components/schemas/WaypointDoc'
          type: array
          title: Waypoints
        speed_profile:
          anyOf:
          - items:
              $ref: '#/components/schemas/SpeedProfilePoint'
            type: array
          - type: 'null'
          title: Speed Profile
      type: object
      required:
      - id
      - n_tracks
      - distance_nm
      - nominal_time_s
      - member_ids
      - waypoints
      title: PathOut
      description: 'One flow''s representative path (Ma Table 2: distance and nominal
        time).'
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
    PhaseOut:
      properties:
        fuel_kg:
          type: number
          title: Fuel Kg
        time_s:
          type: number
          title: Time S
      type: object
      required:
      - fuel_kg
      - time_s
      title: PhaseOut
      description: One phase's fuel and time.
    PlanIn:
      properties:
        callsign:
          type: string
          pattern: ^[A-Z0-9]{2,8}$
          title: Callsign
          description: 'Aircraft identification: 2-8 upper-case letters or digits
            (ICAO Doc 4444 item 7, as the Mode S identification carries it), e.g.
            SAS123'
          examples:
          - SAS123
        aircraft_type:
          type: string
          pattern: ^[A-Za-z0-9]{2,4}$
          title: Aircraft Type
          description: ICAO type designator (Doc 8643), e.g. A320
          examples:
          - A320
        path_library_id:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
          title: Path Library Id
          description: 'Id: letters, digits, ''.'', ''_'', ''-'' (up to 64)'
          examples:
          - demo-esgg
        path_id:
          anyOf:
          - type: string
            pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
            description: 'Id: letters, digits, ''.'', ''_'', ''-'' (up to 64)'
            examples:
            - demo-esgg
          - type: 'null'
          title: Path Id
          description: Force a path; else Ma §4.3 selects
        entry_time:
          type: string
          format: date-time
          title: Entry Time
          description: Time at the paths' first waypoint (UTC), from 1970 to 2999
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
            pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
            description: 'Id: letters, digits, ''.'', ''_'', ''-'' (up to 64)'
            examples:
            - demo-esgg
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
            maximum: 700000.0
            minimum: 1000.0
            description: Aircraft mass [kg]; must lie in the type's OEW..MTOW (default
              90 % of its MLW)
          - type: 'null'
          title: Mass Kg
          description: Mass for the fuel estimate
        no_go_areas:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: No Go Areas
          description: GeoJSON FeatureCollection of Polygons to fly around (Grevtsov
            §5); properties may carry speed_kt and track_deg for a moving area
        fly_around:
          anyOf:
          - $ref: '#/components/schemas/FlyAroundIn'
          - type: 'null'
          description: Fly-around parameters (defaults when no_go_areas is given)
        trajectory_interval_s:
          anyOf:
          - type: number
            maximum: 3600.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Trajectory Interval S
          description: 'Sampling of the answer''s trajectory [s]: the first sample
            at or after each multiple of this from the entry, plus the entry, the
            gate and the threshold; omitted: every sample of the integration (about
            one a kilometre)'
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
          $ref: '#/components/schemas/app__schemas__plans__WindowOut'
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
        advisory:
          anyOf:
          - $ref: '#/components/schemas/app__schemas__plans__AdvisoryOut'
          - type: 'null'
          description: 'GET /v1/flights/{callsign}/plan only: does the flight flying
            this plan meet its STA (fast-time simulation)'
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
    PlanSummary:
      properties:
        path_id:
          type: string
          title: Path Id
        sap:
          type: number
          title: Sap
          description: Speed adjustment parameter (Ma eq. 5)
        iterations:
          type: integer
          title: Iterations
        converged:
          type: boolean
          title: Converged
        entry_time:
          type: string
          format: date-time
          title: Entry Time
          description: 'Time it enters its path: entry + path stretch + holding at
            the feeder fix'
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
          description: eta_runway - sta_runway [s]
        gate_time_error_s:
          type: number
          title: Gate Time Error S
          description: eta_gate - sta_gate [s]
        fuel_kg:
          type: number
          title: Fuel Kg
        wind_source:
          type: string
          title: Wind Source
      type: object
      required:
      - path_id
      - sap
      - iterations
      - converged
      - entry_time
      - eta_gate
      - eta_runway
      - time_error_s
      - gate_time_error_s
      - fuel_kg
      - wind_source
      title: PlanSummary
      description: 'The 4-D plan meeting the flight''s STA (full trajectory: GET /v1/flights/{callsign}/plan).'
    Position:
      properties:
        lat_deg:
          type: number
          maximum: 90.0
          minimum: -90.0
          title: Lat Deg
        lon_deg:
          type: number
          maximum: 180.0
          minimum: -180.0
          title: Lon Deg
      type: object
      required:
      - lat_deg
      - lon_deg
      title: Position
      description: A flight's position (WGS-84).
    PositionList:
      properties:
        airport_icao:
          type: string
          title: Airport Icao
        items:
          items:
            $ref: '#/components/schemas/FlightPosition'
          type: array
          title: Items
      type: object
      required:
      - airport_icao
      - items
      title: PositionList
      description: The latest known position of every flight of an airport that has
        one.
      examples:
      - airport_icao: ESGG
        items:
        - callsign: DEMO06
          lat_deg: 58.3
          lon_deg: 13.28
          source: flight_record
          time: '2019-04-10T08:03:30Z'
    PositionReport:
      properties:
        callsign:
          type: string
          pattern: ^[A-Z0-9]{2,8}$
          title: Callsign
          description: 'Aircraft identification: 2-8 upper-case letters or digits
            (ICAO Doc 4444 item 7, as the Mode S identification carries it), e.g.
            SAS123'
          examples:
          - SAS123
        icao24:
          anyOf:
          - type: string
            pattern: ^[0-9a-fA-F]{6}$
          - type: 'null'
          title: Icao24
          description: 24-bit ICAO address, hex (null when the feed has none)
        time:
          type: string
          format: date-time
          title: Time
          description: Time of the position (ISO-8601 UTC)
        lat_deg:
          type: number
          maximum: 90.0
          minimum: -90.0
          title: Lat Deg
        lon_deg:
          type: number
          maximum: 180.0
          minimum: -180.0
          title: Lon Deg
        altitude_ft:
          type: number
          maximum: 60000.0
          minimum: -1500.0
          title: Altitude Ft
          description: Pressure altitude [ft]
        groundspeed_kt:
          anyOf:
          - type: number
            maximum: 800.0
            minimum: 0.0
          - type: 'null'
          title: Groundspeed Kt
          description: Ground speed [kt]
        track_deg:
          anyOf:
          - type: number
            maximum: 360.0
            minimum: 0.0
          - type: 'null'
          title: Track Deg
          description: True track [deg]
        aircraft_type:
          anyOf:
          - type: string
            pattern: ^[A-Z0-9]{2,4}$
          - type: 'null'
          title: Aircraft Type
          description: ICAO type designator (e.g. A320)
      type: object
      required:
      - callsign
      - time
      - lat_deg
      - lon_deg
      - altitude_ft
      title: PositionReport
      description: One position report of an aircraft, as an ASTERIX / ADS-B feed
        adapter sends it.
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
    ProfilePointOut:
      properties:
        distance_nm:
          type: number
          title: Distance Nm
        time_s:
          type: number
          title: Time S
        altitude_ft:
          type: number
          title: Altitude Ft
        tas_kt:
          type: number
          title: Tas Kt
        mach:
          type: number
          title: Mach
        mass_kg:
          type: number
          title: Mass Kg
        phase:
          type: string
          enum:
          - climb
          - cruise
          - descent
          title: Phase
      type: object
      required:
      - distance_nm
      - time_s
      - altitude_ft
      - tas_kt
      - mach
      - mass_kg
      - phase
      title: ProfilePointOut
      description: 'A point of the profile (energy-state: lift = weight, the speed
        follows the energy).'
    RandomErrorIn:
      properties:
        sigma_kt:
          type: number
          maximum: 40.0
          minimum: 0.0
          title: Sigma Kt
          description: RMS of each component [kt]
        correlation_length_nm:
          type: number
          maximum: 2000.0
          minimum: 1.0
          title: Correlation Length Nm
          description: Horizontal [NM]
          default: 80.0
        vertical_length_ft:
          type: number
          maximum: 100000.0
          minimum: 100.0
          title: Vertical Length Ft
          description: Vertical [ft]
          default: 6500.0
        time_scale_s:
          anyOf:
          - type: number
            maximum: 10000000.0
            minimum: 60.0
          - type: 'null'
          title: Time Scale S
          description: 'None: steady'
          default: 10800.0
        seed:
          type: integer
          maximum: 4294967295.0
          minimum: 0.0
          title: Seed
          default: 0
      type: object
      required:
      - sigma_kt
      title: RandomErrorIn
      description: A spatially correlated random wind error (Gaussian covariance;
        random Fourier modes).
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
    ReferenceIn:
      properties:
        plan:
          anyOf:
          - $ref: '#/components/schemas/PlanIn'
          - type: 'null'
        synthesis:
          anyOf:
          - $ref: '#/components/schemas/SynthesisIn'
          - type: 'null'
      type: object
      title: ReferenceIn
      description: 'What to fly: exactly one of a plan request and a synthesis request.'
    RemovedFlight:
      properties:
        callsign:
          type: string
          title: Callsign
        reason:
          type: string
          title: Reason
          description: landed (low over a threshold, or slow on the ground), left
            (outside the radius, or flying away), or lost (no report for the airport's
            track_timeout_s)
      type: object
      required:
      - callsign
      - reason
      title: RemovedFlight
      description: A flight the batch took out of the schedule.
    RerouteIn:
      properties:
        origin:
          $ref: '#/components/schemas/LatLon'
        destination:
          $ref: '#/components/schemas/LatLon'
        no_go_areas:
          $ref: '#/components/schemas/FeatureCollection'
        safety_distance_nm:
          type: number
          maximum: 100.0
          minimum: 0.5
          title: Safety Distance Nm
          description: Least distance from every area [NM]
        corridor_width_nm:
          type: number
          maximum: 100.0
          minimum: 0.0
          title: Corridor Width Nm
          description: Corridor beyond the safety line for the waypoints [NM]
        grid_step_nm:
          type: number
          maximum: 50.0
          minimum: 0.1
          title: Grid Step Nm
          description: Safety-map grid step [NM]; a map over the node limit is a 422
            naming it
        groundspeed_kt:
          type: number
          maximum: 800.0
          minimum: 50.0
          title: Groundspeed Kt
          description: Ground speed [kt] (the true airspeed when a wind is given)
        criterion:
          type: string
          enum:
          - shortest
          - fastest
          - fewest_turns
          title: Criterion
          default: shortest
        wind:
          anyOf:
          - $ref: '#/components/schemas/Wind'
          - type: 'null'
      type: object
      required:
      - origin
      - destination
      - no_go_areas
      - safety_distance_nm
      - corridor_width_nm
      - grid_step_nm
      - groundspeed_kt
      title: RerouteIn
      description: A fly-around request.
      examples:
      - corridor_width_nm: 3
        criterion: shortest
        destination:
          lat_deg: 57.66
          lon_deg: 12.29
        grid_step_nm: 1
        groundspeed_kt: 250
        no_go_areas:
          features:
          - geometry:
              coordinates:
              - - - 11.7
                  - 57.78
                - - 11.86
                  - 57.76
                - - 11.92
                  - 57.84
                - - 11.84
                  - 57.9
                - - 11.76
                  - 57.86
                - - 11.72
                  - 57.88
                - - 11.66
                  - 57.84
                - - 11.7
                  - 57.78
              type: Polygon
            properties:
              name: CB cell
            type: Feature
          - geometry:
              coordinates:
              - 12.25
              - 57.62
              type: Point
            properties:
              name: traffic
              radius_nm: 0
              speed_kt: 250
              track_deg: 300
            type: Feature
          type: FeatureCollection
        origin:
          lat_deg: 57.95
          lon_deg: 11.35
        safety_distance_nm: 5
    RerouteOut:
      properties:
        routes:
          items:
            $ref: '#/components/schemas/RouteOut'
          type: array
          title: Routes
        chosen_index:
          anyOf:
          - type: integer
          - type: 'null'
          title: Chosen Index
        criterion:
          type: string
          title: Criterion
        message:
          type: string
          title: Message
        notes:
          items:
            type: string
          type: array
          title: Notes
        geojson:
          additionalProperties: true
          type: object
          title: Geojson
          description: The routes as a GeoJSON FeatureCollection of LineStrings
      type: object
      required:
      - routes
      - chosen_index
      - criterion
      - message
      - notes
      - geojson
      title: RerouteOut
      description: Every route found (the direct one first when clear) and the chosen
        one.
    RouteOut:
      properties:
        waypoints:
          items:
            $ref: '#/components/schemas/WaypointOut'
          type: array
          title: Waypoints
        length_nm:
          type: number
          title: Length Nm
        time_s:
          type: number
          title: Time S
        min_clearance_nm:
          anyOf:
          - type: number
          - type: 'null'
          title: Min Clearance Nm
          description: Least distance to any area [NM]; null without areas
        n_turns:
          type: integer
          title: N Turns
        max_turn_deg:
          type: number
          title: Max Turn Deg
        method:
          type: string
          enum:
          - tangents
          - visibility
          title: Method
          description: 'How it was found: the paper''s tangent/pseudo-waypoint generation
            (Grevtsov §5.2) or the shortest-path safety net over the safety-distance
            contours'
      type: object
      required:
      - waypoints
      - length_nm
      - time_s
      - min_clearance_nm
      - n_turns
      - max_turn_deg
      - method
      title: RouteOut
      description: One fly-around route.
    RoutePointIn:
      properties:
        lat_deg:
          type: number
          maximum: 90.0
          minimum: -90.0
          title: Lat Deg
        lon_deg:
          type: number
          maximum: 180.0
          minimum: -180.0
          title: Lon Deg
      type: object
      required:
      - lat_deg
      - lon_deg
      title: RoutePointIn
      description: A route point (WGS-84).
    RunwayConfig:
      properties:
        id:
          type: string
          pattern: ^(0[1-9]|[12][0-9]|3[0-6])[LCR]?$
          title: Id
          description: 'Runway designator (ICAO Annex 14): 01-36 and optionally L/C/R,
            e.g. 03'
          examples:
          - '03'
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
          exclusiveMaximum: 360.0
          minimum: 0.0
          title: Heading Deg
          description: True heading of the landing direction
        gate_distance_nm:
          type: number
          maximum: 40.0
          exclusiveMinimum: 0.0
          title: Gate Distance Nm
          description: Gate (merge point / FAF) distance to threshold [NM]
          default: 10.0
        elevation_ft:
          anyOf:
          - type: number
            maximum: 20000.0
            minimum: -1500.0
          - type: 'null'
          title: Elevation Ft
          description: 'Threshold elevation [ft] (null: not known)'
      type: object
      required:
      - id
      - threshold_lat_deg
      - threshold_lon_deg
      - heading_deg
      title: RunwayConfig
      description: A landing runway.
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
    RunwayShare:
      properties:
        runway:
          type: string
          title: Runway
        n_arrivals:
          type: integer
          title: N Arrivals
          description: Arrivals that landed on it
        share:
          type: number
          title: Share
          description: Their share of the library's arrivals (0..1)
        path_ids:
          items:
            type: string
          type: array
          title: Path Ids
          description: The paths learnt from them
      type: object
      required:
      - runway
      - n_arrivals
      - share
      - path_ids
      title: RunwayShare
      description: One landing runway of a library's arrivals.
    RunwaysInUseIn:
      properties:
        runways:
          items:
            type: string
            pattern: ^(0[1-9]|[12][0-9]|3[0-6])[LCR]?$
            description: 'Runway designator (ICAO Annex 14): 01-36 and optionally
              L/C/R, e.g. 03'
            examples:
            - '03'
          type: array
          maxItems: 20
          minItems: 1
          title: Runways
          description: Runway ids of the airport configuration
        time:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Time
          description: 'When the change is made (default: the server''s clock); the
            new schedule''s freeze horizon counts from it (a replay gives its own
            time)'
      type: object
      required:
      - runways
      title: RunwaysInUseIn
      description: The runways arrivals land on now (a planner's change of the runway
        configuration).
      examples:
      - runways:
        - '03'
    RunwaysInUseOut:
      properties:
        airport_icao:
          type: string
          title: Airport Icao
        runways_in_use:
          items:
            type: string
          type: array
          title: Runways In Use
        version:
          type: integer
          title: Version
          description: The schedule version stored by this change
      type: object
      required:
      - airport_icao
      - runways_in_use
      - version
      title: RunwaysInUseOut
      description: The runways in use and the schedule version that applied them.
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
    ScheduleOut:
      properties:
        airport_icao:
          type: string
          title: Airport Icao
        version:
          type: integer
          title: Version
        generated_at:
          type: string
          format: date-time
          title: Generated At
        freeze_horizon_s:
          type: number
          title: Freeze Horizon S
        sequence:
          items:
            $ref: '#/components/schemas/SequenceEntry'
          type: array
          title: Sequence
      type: object
      required:
      - airport_icao
      - version
      - generated_at
      - freeze_horizon_s
      - sequence
      title: ScheduleOut
      description: The latest schedule version of an airport.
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
    SequenceEntry:
      properties:
        callsign:
          type: string
          title: Callsign
        runway:
          type: string
          title: Runway
        position:
          type: integer
          title: Position
        eta_gate:
          type: string
          format: date-time
          title: Eta Gate
        sta_gate:
          type: string
          format: date-time
          title: Sta Gate
        eta_runway:
          type: string
          format: date-time
          title: Eta Runway
        sta_runway:
          type: string
          format: date-time
          title: Sta Runway
        delay_s:
          type: number
          title: Delay S
        absorption:
          $ref: '#/components/schemas/Absorption'
        frozen:
          type: boolean
          title: Frozen
        eta_window:
          anyOf:
          - $ref: '#/components/schemas/EtaWindowOut'
          - type: 'null'
        plan:
          anyOf:
          - $ref: '#/components/schemas/PlanSummary'
          - type: 'null'
          description: The 4-D plan meeting the STAs, for flights on a library path
        plan_note:
          anyOf:
          - type: string
          - type: 'null'
          title: Plan Note
          description: Why the flight has no plan, if so
        prediction:
          anyOf:
          - $ref: '#/components/schemas/EtaPrediction'
          - type: 'null'
          description: P50 and 80% interval of the ETA at the threshold from the flight's
            track (surveillance-tracked flights on a library path; null otherwise)
        advisory:
          anyOf:
          - $ref: '#/components/schemas/app__schemas__fuel__AdvisoryOut'
          - type: 'null'
          description: The cheapest way to absorb the delay in fuel (beside `absorption`)
        fuel_kg:
          anyOf:
          - type: number
          - type: 'null'
          title: Fuel Kg
          description: Extra fuel of the advised absorption [kg]
      type: object
      required:
      - callsign
      - runway
      - position
      - eta_gate
      - sta_gate
      - eta_runway
      - sta_runway
      - delay_s
      - absorption
      - frozen
      title: SequenceEntry
      description: One flight of the schedule.
    SimulationIn:
      properties:
        reference:
          $ref: '#/components/schemas/ReferenceIn'
        aircraft_type:
          anyOf:
          - type: string
            pattern: ^[A-Za-z0-9]{2,4}$
            description: ICAO type designator (Doc 8643), e.g. A320
            examples:
            - A320
          - type: 'null'
          title: Aircraft Type
          description: 'openap type flown (forces, envelope); default: the plan''s
            type, or E72''s STOL autopilot model without forces for a synthesis'
        mass_kg:
          anyOf:
          - type: number
            maximum: 700000.0
            minimum: 1000.0
          - type: 'null'
          title: Mass Kg
        truth_wind:
          $ref: '#/components/schemas/TruthWindIn'
        time_control:
          type: boolean
          title: Time Control
          description: E72 along-track (time) feedback on
          default: true
        wind_estimator:
          type: boolean
          title: Wind Estimator
          description: Estimate the wind error in flight
          default: false
        initial_offset:
          $ref: '#/components/schemas/OffsetIn'
        step_s:
          type: number
          maximum: 5.0
          minimum: 0.1
          title: Step S
          description: Integration step [s]
          default: 1.0
        output_interval_s:
          type: number
          maximum: 600.0
          minimum: 0.1
          title: Output Interval S
          description: Between samples [s]
          default: 10.0
      type: object
      required:
      - reference
      title: SimulationIn
      description: A fast-time closed-loop run (planner.simulation; Erzberger & Pecsvaradi
        1972).
      examples:
      - output_interval_s: 10
        reference:
          synthesis:
            accel_kt_s: 0.8887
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
        step_s: 0.5
        time_control: true
        truth_wind:
          uniform_error:
            direction_from_deg: 0
            speed_kt: 10
        wind_estimator: false
    SimulationOut:
      properties:
        reference_kind:
          type: string
          enum:
          - plan
          - synthesis
          title: Reference Kind
        aircraft_model:
          type: string
          title: Aircraft Model
          description: openap type, or 'E72 STOL autopilot model'
        truth_wind:
          type: string
          title: Truth Wind
        time_control:
          type: boolean
          title: Time Control
        wind_estimator:
          type: boolean
          title: Wind Estimator
        gate_time_error_s:
          anyOf:
          - type: number
          - type: 'null'
          title: Gate Time Error S
          description: Against the plan's (synthesis') gate time; late > 0; null when
            not reached
        threshold_time_error_s:
          anyOf:
          - type: number
          - type: 'null'
          title: Threshold Time Error S
          description: Against the plan's (synthesis') threshold time; late > 0; null
            when not reached
        reference_gate_delay_s:
          type: number
          title: Reference Gate Delay S
          description: 'How much later than the plan the flyable reference itself
            passes the gate: the plan''s speed changes (its final starts at approach
            speed) flown at the airspeed-rate limit, the threshold time kept; 0 when
            the plan is flyable as timed'
        reference_threshold_delay_s:
          type: number
          title: Reference Threshold Delay S
          description: The same at the threshold (0 unless the plan's speeds cannot
            be re-timed)
        final_position_error_ft:
          type: number
          title: Final Position Error Ft
        max_cross_track_error_ft:
          type: number
          title: Max Cross Track Error Ft
        max_altitude_error_ft:
          type: number
          title: Max Altitude Error Ft
        max_bank_deg:
          type: number
          title: Max Bank Deg
        bank_limited_s:
          type: number
          title: Bank Limited S
          description: Time at the bank limit [s]
        bank_limit_deg:
          type: number
          title: Bank Limit Deg
        speed_limited_s:
          type: number
          title: Speed Limited S
          description: Time with the airspeed rate at a limit [s]
        mean_throttle:
          type: number
          title: Mean Throttle
        throttle_activity:
          type: number
          title: Throttle Activity
          description: Sum of |throttle changes| between samples
        fuel_kg:
          type: number
          title: Fuel Kg
        steps:
          type: integer
          title: Steps
        samples:
          items:
            $ref: '#/components/schemas/SimulationSampleOut'
          type: array
          title: Samples
      type: object
      required:
      - reference_kind
      - aircraft_model
      - truth_wind
      - time_control
      - wind_estimator
      - gate_time_error_s
      - threshold_time_error_s
      - reference_gate_delay_s
      - reference_threshold_delay_s
      - final_position_error_ft
      - max_cross_track_error_ft
      - max_altitude_error_ft
      - max_bank_deg
      - bank_limited_s
      - bank_limit_deg
      - speed_limited_s
      - mean_throttle
      - throttle_activity
      - fuel_kg
      - steps
      - samples
      title: SimulationOut
      description: What was flown and how well it met the reference.
    SimulationSampleOut:
      properties:
        t_s:
          type: number
          title: T S
          description: Time from the reference's start [s]
        lat_deg:
          type: number
          title: Lat Deg
        lon_deg:
          type: number
          title: Lon Deg
        altitude_ft:
          type: number
          title: Altitude Ft
        tas_kt:
          type: number
          title: Tas Kt
        groundspeed_kt:
          type: number
          title: Groundspeed Kt
        bank_deg:
          type: number
          title: Bank Deg
        throttle:
          type: number
          title: Throttle
          description: 0 idle .. 1 maximum thrust (0 without forces)
        along_error_ft:
          type: number
          title: Along Error Ft
          description: Ahead of the scheduled reference [ft]
        cross_error_ft:
          type: number
          title: Cross Error Ft
          description: Right of the reference path [ft]
        altitude_error_ft:
          type: number
          title: Altitude Error Ft
      type: object
      required:
      - t_s
      - lat_deg
      - lon_deg
      - altitude_ft
      - tas_kt
      - groundspeed_kt
      - bank_deg
      - throttle
      - along_error_ft
      - cross_error_ft
      - altitude_error_ft
      title: SimulationSampleOut
      description: One sample of the flown trajectory and its errors against the scheduled
        reference.
    SolveAircraft:
      properties:
        id:
          type: string
          pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
          title: Id
          description: 'Id: letters, digits, ''.'', ''_'', ''-'' (up to 64)'
          examples:
          - demo-esgg
        earliest_s:
          type: number
          maximum: 10000000000.0
          minimum: -10000000000.0
          title: Earliest S
          description: Earliest landing time [s]
        target_s:
          type: number
          maximum: 10000000000.0
          minimum: -10000000000.0
          title: Target S
          description: Target landing time [s]
        latest_s:
          type: number
          maximum: 10000000000.0
          minimum: -10000000000.0
          title: Latest S
          description: Latest landing time [s]
        cost_early_per_s:
          type: number
          maximum: 1000000.0
          minimum: 0.0
          title: Cost Early Per S
          description: Cost per second early [1/s]
          default: 1.0
        cost_late_per_s:
          type: number
          maximum: 1000000.0
          minimum: 0.0
          title: Cost Late Per S
          description: Cost per second late [1/s]
          default: 1.0
        wake_category:
          anyOf:
          - type: string
            pattern: ^[A-Z]{1,2}$
            description: ICAO J/H/M/L or RECAT-EU A..F
            examples:
            - M
          - type: 'null'
          title: Wake Category
          description: ICAO J/H/M/L or RECAT-EU A..F; needed when `separation` is
            given
        groundspeed_kt:
          anyOf:
          - type: number
            maximum: 400.0
            minimum: 30.0
          - type: 'null'
          title: Groundspeed Kt
          description: Final-approach ground speed [kt]; default per category
      type: object
      required:
      - id
      - earliest_s
      - target_s
      - latest_s
      title: SolveAircraft
      description: One aircraft of a static landing problem (times in seconds on any
        common origin).
    SolveIn:
      properties:
        aircraft:
          items:
            $ref: '#/components/schemas/SolveAircraft'
          type: array
          maxItems: 1000
          minItems: 1
          title: Aircraft
        separation_s:
          anyOf:
          - items:
              items:
                type: number
                maximum: 86400.0
                minimum: 0.0
              type: array
              maxItems: 1000
            type: array
            maxItems: 1000
          - type: 'null'
          title: Separation S
          description: Full separation matrix [s], row = leader, column = follower
        separation:
          anyOf:
          - type: string
            enum:
            - icao
            - recat_eu
          - type: 'null'
          title: Separation
        runways:
          type: integer
          maximum: 10.0
          minimum: 1.0
          title: Runways
          default: 1
        method:
          type: string
          enum:
          - fcfs
          - cps
          - optimal
          title: Method
          default: optimal
        max_shift:
          type: integer
          maximum: 6.0
          minimum: 0.0
          title: Max Shift
          description: CPS maximum position shift
          default: 2
        time_limit_s:
          type: number
          maximum: 600.0
          exclusiveMinimum: 0.0
          title: Time Limit S
          description: Solver time limit [s]
          default: 10.0
      type: object
      required:
      - aircraft
      title: SolveIn
      description: Stateless what-if solver input.
      examples:
      - aircraft:
        - earliest_s: 0
          id: A
          latest_s: 600
          target_s: 60
        - earliest_s: 0
          id: B
          latest_s: 600
          target_s: 70
        method: optimal
        runways: 1
        separation_s:
        - - 0
          - 90
        - - 120
          - 0
    SolveOut:
      properties:
        landings:
          items:
            $ref: '#/components/schemas/Landing'
          type: array
          title: Landings
        cost:
          type: number
          title: Cost
        method:
          type: string
          title: Method
        optimal:
          type: boolean
          title: Optimal
        gap:
          anyOf:
          - type: number
          - type: 'null'
          title: Gap
        feasible:
          type: boolean
          title: Feasible
        message:
          type: string
          title: Message
        elapsed_s:
          type: number
          title: Elapsed S
      type: object
      required:
      - landings
      - cost
      - method
      - optimal
      - feasible
      - message
      - elapsed_s
      title: SolveOut
      description: Solver result.
    SpeedProfilePoint:
      properties:
        distance_to_go_nm:
          type: number
          maximum: 2000.0
          minimum: 0.0
          title: Distance To Go Nm
          description: Along the path to its end [NM]
        groundspeed_kt:
          type: number
          maximum: 1000.0
          minimum: 0.0
          title: Groundspeed Kt
          description: Ground speed [kt]
        time_to_go_s:
          type: number
          maximum: 172800.0
          minimum: 0.0
          title: Time To Go S
          description: Nominal time to the path's end [s]
      type: object
      required:
      - distance_to_go_nm
      - groundspeed_kt
      - time_to_go_s
      title: SpeedProfilePoint
      description: One sample of a path's nominal speed profile (median over its members).
    SurveillanceIn:
      properties:
        reports:
          items:
            $ref: '#/components/schemas/PositionReport'
          type: array
          maxItems: 2000
          minItems: 1
          title: Reports
      type: object
      required:
      - reports
      title: SurveillanceIn
      description: A batch of position reports for one airport.
      examples:
      - reports:
        - aircraft_type: A320
          altitude_ft: 14000
          callsign: SAS123
          groundspeed_kt: 320
          icao24: 4ca7b5
          lat_deg: 57.95
          lon_deg: 11.62
          time: '2019-04-10T07:50:00Z'
          track_deg: 120
    SurveillanceOut:
      properties:
        airport_icao:
          type: string
          title: Airport Icao
        received:
          type: integer
          title: Received
          description: Reports in the batch
        accepted:
          type: integer
          title: Accepted
          description: Reports appended to the flights' live tracks
        dropped:
          $ref: '#/components/schemas/DroppedCounts'
        created:
          items:
            type: string
          type: array
          title: Created
          description: Inbound flights that joined the schedule
        updated:
          items:
            type: string
          type: array
          title: Updated
          description: Scheduled flights whose position was updated
        removed:
          items:
            $ref: '#/components/schemas/RemovedFlight'
          type: array
          title: Removed
        matched:
          type: integer
          title: Matched
          description: Flights whose path, runway and ETA were predicted again
        feed_time:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Feed Time
          description: 'Newest report time taken: the schedule''s ''now'' for the
            freeze horizon'
        version:
          anyOf:
          - type: integer
          - type: 'null'
          title: Version
          description: The schedule version after the batch (a new one when flights
            changed)
        schedule_changed:
          type: boolean
          title: Schedule Changed
      type: object
      required:
      - airport_icao
      - received
      - accepted
      - dropped
      - created
      - updated
      - removed
      - matched
      - version
      - schedule_changed
      title: SurveillanceOut
      description: What the batch changed.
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
          minimum: 30.0
          title: Initial Airspeed Kt
          description: Airspeed [kt]
        accel_kt_s:
          type: number
          maximum: 20.0
          minimum: 0.05
          title: Accel Kt S
          description: Airspeed acceleration limit [kt/s]
        max_bank_deg:
          anyOf:
          - type: number
            maximum: 75.0
            minimum: 1.0
          - type: 'null'
          title: Max Bank Deg
          description: Bank limit [deg]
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
            maxItems: 200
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
    TimeModelDoc:
      properties:
        speed_decay_nm:
          type: number
          maximum: 1000.0
          minimum: 0.0
          title: Speed Decay Nm
          description: 'Distance over which a speed deviation decays [NM] (0: speed
            ignored)'
          default: 20.0
        altitude_time_s_per_ft:
          type: number
          maximum: 1.0
          minimum: -1.0
          title: Altitude Time S Per Ft
          description: Time added per foot above the path's median altitude [s/ft]
          default: 0.0
        speed_window_s:
          type: number
          maximum: 3600.0
          exclusiveMinimum: 0.0
          title: Speed Window S
          description: The track's last stretch the speed ratio is measured over [s]
          default: 60.0
        ratio_min:
          type: number
          maximum: 1.0
          minimum: 0.1
          title: Ratio Min
          description: The speed ratio is clipped to [ratio_min, ratio_max]
          default: 0.7
        ratio_max:
          type: number
          maximum: 10.0
          minimum: 1.0
          title: Ratio Max
          default: 1.4
      type: object
      title: TimeModelDoc
      description: 'How a matched flight''s state conditions its time to go (``radar_analysis.time_to_go``):

        each remaining leg''s nominal time is divided by ``1 + (rho - 1) exp(-s /
        speed_decay)``

        (``rho`` the flight''s speed over the flow''s, ``s`` the distance from the
        flight to the

        leg), and ``altitude_time_s_per_ft`` is added per foot above the path''s median
        altitude.

        Learnt from the member tracks when a library is built; the defaults are the
        unfitted

        model''s.'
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
    TrackDayList:
      properties:
        items:
          items:
            $ref: '#/components/schemas/DayReportOut'
          type: array
          title: Items
      type: object
      required:
      - items
      title: TrackDayList
      description: Stored days, oldest first.
    TrackPoint:
      properties:
        time:
          type: string
          format: date-time
          title: Time
          description: UTC instant, from 1970 to 2999
        lat_deg:
          type: number
          maximum: 90.0
          minimum: -90.0
          title: Lat Deg
          description: Latitude [deg WGS-84]
        lon_deg:
          type: number
          maximum: 180.0
          minimum: -180.0
          title: Lon Deg
          description: Longitude [deg WGS-84]
        altitude_ft:
          type: number
          maximum: 60000.0
          minimum: -1500.0
          title: Altitude Ft
          description: Pressure altitude [ft]
        groundspeed_kt:
          anyOf:
          - type: number
            maximum: 1000.0
            minimum: 0.0
            description: Ground speed [kt]
          - type: 'null'
          title: Groundspeed Kt
          description: Optional. The flight's speed is measured from its positions
            and times over the library's speed window; the last point's ground speed
            is used instead only when the points span no time
      type: object
      required:
      - time
      - lat_deg
      - lon_deg
      - altitude_ft
      title: TrackPoint
      description: One surveillance point of the flight so far.
    TrackSetList:
      properties:
        items:
          items:
            $ref: '#/components/schemas/TrackSetOut'
          type: array
          title: Items
      type: object
      required:
      - items
      title: TrackSetList
      description: Every stored track set, newest first.
    TrackSetOut:
      properties:
        id:
          type: string
          title: Id
        sha256:
          type: string
          title: Sha256
          description: Content hash of the uploaded bytes
        filename:
          type: string
          title: Filename
        preset:
          type: string
          enum:
          - opensky
          - esgg
          - eidw
          - osn
          title: Preset
          description: Column layout the file was read with
        n_points:
          type: integer
          title: N Points
          description: Valid points kept
        n_flights:
          type: integer
          title: N Flights
          description: Distinct flights (icao24 + callsign, or the preset's key)
        start:
          type: string
          format: date-time
          title: Start
          description: First point's time (UTC)
        end:
          type: string
          format: date-time
          title: End
          description: Last point's time (UTC)
        report:
          $ref: '#/components/schemas/IngestionReport'
        created_at:
          type: string
          format: date-time
          title: Created At
      type: object
      required:
      - id
      - sha256
      - filename
      - preset
      - n_points
      - n_flights
      - start
      - end
      - report
      - created_at
      title: TrackSetOut
      description: 'An accepted track file: what it holds (after validation) and its
        ingestion report.'
      examples:
      - created_at: '2026-12-12T08:30:00Z'
        end: '2019-04-10T21:34:51Z'
        filename: ESGG_190410_actual_trajectories_with_IDs.csv.gz
        id: demo-esgg-tracks
        n_flights: 90
        n_points: 9739
        preset: esgg
        report:
          n_duplicates_dropped: 0
          n_impossible_dropped: 0
          n_rows: 9739
        sha256: 25cd0d88ea2b1f36200ea2f1ed62ec8ce7c8c6be02ee2dffa3202e475435593e
        start: '2019-04-10T03:24:06Z'
    TrackStoreIngestOut:
      properties:
        airport_icao:
          type: string
          title: Airport Icao
        days:
          items:
            $ref: '#/components/schemas/DayReportOut'
          type: array
          title: Days
          description: 'Days written: those the file touched and stored neighbours
            re-joined'
        n_rows:
          type: integer
          title: N Rows
          description: Rows read
        n_points:
          type: integer
          title: N Points
          description: Valid points read
        n_batches:
          type: integer
          title: N Batches
          description: Batches the file was read in (never all at once)
        n_undated_dropped:
          type: integer
          title: N Undated Dropped
          description: Rows without a usable time (in no day)
      type: object
      required:
      - airport_icao
      - days
      - n_rows
      - n_points
      - n_batches
      - n_undated_dropped
      title: TrackStoreIngestOut
      description: 'An ingest run: the days it wrote (durable when this answer is
        sent) and its totals.'
      examples:
      - airport_icao: EIDW
        days: []
        n_batches: 1
        n_points: 43689
        n_rows: 43689
        n_undated_dropped: 0
    TrackStoreRange:
      properties:
        from_day:
          type: string
          format: date
          title: From Day
          description: First UTC day (ISO date, e.g. 2022-07-08)
        to_day:
          type: string
          format: date
          title: To Day
          description: Last UTC day, inclusive (ISO date)
      type: object
      required:
      - from_day
      - to_day
      title: TrackStoreRange
      description: UTC days ``from_day`` .. ``to_day`` (inclusive) of the airport's
        track store.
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
    TruthWindIn:
      properties:
        grib_id:
          anyOf:
          - type: string
            pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
            description: 'Id: letters, digits, ''.'', ''_'', ''-'' (up to 64)'
            examples:
            - demo-esgg
          - type: 'null'
          title: Grib Id
          description: 'Truth field; default: the reference''s wind'
        uniform_error:
          anyOf:
          - $ref: '#/components/schemas/UniformErrorIn'
          - type: 'null'
        random_error:
          anyOf:
          - $ref: '#/components/schemas/RandomErrorIn'
          - type: 'null'
      type: object
      title: TruthWindIn
      description: 'The wind the aircraft actually meets: ``grib_id`` (another stored
        forecast/analysis;

        default: the reference''s own wind) plus ``uniform_error`` and/or ``random_error``.'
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
    UniformErrorIn:
      properties:
        speed_kt:
          type: number
          maximum: 100.0
          minimum: 0.0
          title: Speed Kt
        direction_from_deg:
          type: number
          maximum: 360.0
          minimum: 0.0
          title: Direction From Deg
      type: object
      required:
      - speed_kt
      - direction_from_deg
      title: UniformErrorIn
      description: A constant wind added to the truth (E72's "constant wind error").
    UniformWindIn:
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
      title: UniformWindIn
      description: A steady wind, the same everywhere.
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
    WaypointDoc:
      properties:
        name:
          anyOf:
          - type: string
            pattern: ^[A-Za-z0-9][A-Za-z0-9_-]{0,31}$
            description: Fix name, e.g. ENTRY-SW
            examples:
            - ENTRY-SW
          - type: 'null'
          title: Name
          description: Named fix it was snapped to
        lat_deg:
          type: number
          maximum: 90.0
          minimum: -90.0
          title: Lat Deg
          description: Latitude [deg WGS-84]
        lon_deg:
          type: number
          maximum: 180.0
          minimum: -180.0
          title: Lon Deg
          description: Longitude [deg WGS-84]
        distance_to_go_nm:
          anyOf:
          - type: number
            maximum: 2000.0
            minimum: 0.0
          - type: 'null'
          title: Distance To Go Nm
          description: Along the path to its last waypoint [NM]; on PUT give it for
            every waypoint or none (then computed along the great circles)
        altitude_ft:
          $ref: '#/components/schemas/AltitudeRangeFt'
        groundspeed_kt:
          $ref: '#/components/schemas/GroundspeedRangeKt'
      type: object
      required:
      - lat_deg
      - lon_deg
      - altitude_ft
      - groundspeed_kt
      title: WaypointDoc
      description: 'One waypoint: position, altitude and ground-speed ranges, distance
        to the path''s end.'
    WaypointIn:
      properties:
        x_ft:
          anyOf:
          - type: number
            maximum: 3000000.0
            minimum: -3000000.0
          - type: 'null'
          title: X Ft
          description: Along the landing direction [ft]
        y_ft:
          anyOf:
          - type: number
            maximum: 3000000.0
            minimum: -3000000.0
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
            minimum: 100.0
          - type: 'null'
          title: Turn Radius Ft
          description: Turn radius [ft]
        speed_min_kt:
          type: number
          maximum: 1000.0
          minimum: 30.0
          title: Speed Min Kt
          description: Airspeed [kt]
        speed_max_kt:
          type: number
          maximum: 1000.0
          minimum: 30.0
          title: Speed Max Kt
          description: Airspeed [kt]
        time_s:
          anyOf:
          - type: number
            maximum: 86400.0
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
    WaypointOut:
      properties:
        lat_deg:
          type: number
          title: Lat Deg
        lon_deg:
          type: number
          title: Lon Deg
      type: object
      required:
      - lat_deg
      - lon_deg
      title: WaypointOut
      description: A route waypoint [deg WGS-84].
    Wind:
      properties:
        speed_kt:
          type: number
          maximum: 300.0
          minimum: 0.0
          title: Speed Kt
          description: Wind speed [kt]
        direction_from_deg:
          type: number
          maximum: 360.0
          minimum: 0.0
          title: Direction From Deg
          description: Direction it blows from [deg]
      type: object
      required:
      - speed_kt
      - direction_from_deg
      title: Wind
      description: A steady wind.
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
    WindOut:
      properties:
        grib_id:
          type: string
          title: Grib Id
        vertical_coordinate:
          type: string
          enum:
          - geopotential
          - pressure
          title: Vertical Coordinate
        points:
          items:
            $ref: '#/components/schemas/WindValue'
          type: array
          title: Points
      type: object
      required:
      - grib_id
      - vertical_coordinate
      - points
      title: WindOut
      description: The answer, one value per query point, in order.
    WindPoint:
      properties:
        lat_deg:
          type: number
          maximum: 90.0
          minimum: -90.0
          title: Lat Deg
          description: Latitude [deg WGS-84]
        lon_deg:
          type: number
          maximum: 360.0
          minimum: -360.0
          title: Lon Deg
          description: Longitude [deg WGS-84], -180..180 or 0..360
        altitude_ft:
          type: number
          maximum: 150000.0
          minimum: -1500.0
          title: Altitude Ft
          description: Altitude [ft] (see vertical_coordinate)
        time:
          type: string
          format: date-time
          title: Time
      type: object
      required:
      - lat_deg
      - lon_deg
      - altitude_ft
      - time
      title: WindPoint
      description: A 4-D query point.
    WindQuery:
      properties:
        grib_id:
          anyOf:
          - type: string
            pattern: ^[A-Za-z0-9][A-Za-z0-9._-]{0,63}$
            description: 'Id: letters, digits, ''.'', ''_'', ''-'' (up to 64)'
            examples:
            - demo-esgg
          - type: 'null'
          title: Grib Id
          description: Forecast to use; else the newest whose time range and area
            cover every point
        points:
          items:
            $ref: '#/components/schemas/WindPoint'
          type: array
          maxItems: 100000
          minItems: 1
          title: Points
      type: object
      required:
      - points
      title: WindQuery
      description: Points to query; without ``grib_id`` the newest file covering them
        answers.
      examples:
      - grib_id: demo-esgg-era5
        points:
        - altitude_ft: 10000
          lat_deg: 57.66
          lon_deg: 12.28
          time: '2019-04-10T08:30:00Z'
        - altitude_ft: 35000
          lat_deg: 58.2
          lon_deg: 11.5
          time: '2019-04-10T12:00:00Z'
    WindValue:
      properties:
        u_kt:
          anyOf:
          - type: number
          - type: 'null'
          title: U Kt
          description: 'Towards east [kt] (null: missing in the file)'
        v_kt:
          anyOf:
          - type: number
          - type: 'null'
          title: V Kt
          description: Towards north [kt]
        speed_kt:
          anyOf:
          - type: number
          - type: 'null'
          title: Speed Kt
        direction_from_deg:
          anyOf:
          - type: number
          - type: 'null'
          title: Direction From Deg
          description: 'Meteorological: where the wind blows from, clockwise from
            north [deg]'
        temperature_k:
          anyOf:
          - type: number
          - type: 'null'
          title: Temperature K
      type: object
      required:
      - u_kt
      - v_kt
      - speed_kt
      - direction_from_deg
      - temperature_k
      title: WindValue
      description: Wind and temperature at one point.
    app__schemas__fuel__AdvisoryOut:
      properties:
        delay_s:
          type: number
          title: Delay S
        actions:
          items:
            $ref: '#/components/schemas/AdvisoryPartOut'
          type: array
          title: Actions
        fuel_kg:
          type: number
          title: Fuel Kg
          description: Extra fuel of the advised absorption [kg]
        rule_fuel_kg:
          type: number
          title: Rule Fuel Kg
          description: The same delay absorbed by `absorption` [kg]
        all_holding_fuel_kg:
          type: number
          title: All Holding Fuel Kg
          description: The same delay all held [kg]
        windows_s:
          additionalProperties:
            type: number
          type: object
          title: Windows S
          description: Most seconds each action can absorb
        mass_kg:
          type: number
          title: Mass Kg
          description: Mass the fuel was priced at
        horizon_nm:
          type: number
          title: Horizon Nm
          description: Distance to the feeder fix where the advice starts
      type: object
      required:
      - delay_s
      - actions
      - fuel_kg
      - rule_fuel_kg
      - all_holding_fuel_kg
      - windows_s
      - mass_kg
      - horizon_nm
      title: AdvisoryOut
      description: The cheapest way to absorb the entry's delay, beside the current
        rule's split.
    app__schemas__fuel__WindowOut:
      properties:
        earliest_s:
          type: number
          title: Earliest S
        latest_s:
          type: number
          title: Latest S
      type: object
      required:
      - earliest_s
      - latest_s
      title: WindowOut
      description: Reachable flight times [s] within the cruise limits.
    app__schemas__plans__AdvisoryOut:
      properties:
        meets_sta:
          type: boolean
          title: Meets Sta
        tolerance_s:
          type: number
          title: Tolerance S
        target:
          type: string
          enum:
          - runway
          - gate
          title: Target
        time_error_s:
          anyOf:
          - type: number
          - type: 'null'
          title: Time Error S
          description: Flown minus STA at the target [s]
        gate_time_error_s:
          anyOf:
          - type: number
          - type: 'null'
          title: Gate Time Error S
          description: Flown minus planned at the gate [s]
        threshold_time_error_s:
          anyOf:
          - type: number
          - type: 'null'
          title: Threshold Time Error S
          description: Flown minus planned at the threshold [s]
        flyable:
          type: boolean
          title: Flyable
        reason:
          anyOf:
          - type: string
          - type: 'null'
          title: Reason
        max_cross_track_error_nm:
          type: number
          title: Max Cross Track Error Nm
        fuel_kg:
          type: number
          title: Fuel Kg
        speed_limited_s:
          type: number
          title: Speed Limited S
          description: Time flown with the airspeed rate at a limit (thrust, speedbrakes)
            [s]
        method:
          type: string
          title: Method
      type: object
      required:
      - meets_sta
      - tolerance_s
      - target
      - time_error_s
      - gate_time_error_s
      - threshold_time_error_s
      - flyable
      - reason
      - max_cross_track_error_nm
      - fuel_kg
      - speed_limited_s
      - method
      title: AdvisoryOut
      description: 'Advisory check: the flight flying this plan in fast time (planner.simulation),
        closed

        loop with time control through the plan''s forecast. ``meets_sta``: the target
        point is

        crossed within ``tolerance_s`` of the STA and the aircraft can fly the reference.'
    app__schemas__plans__WindowOut:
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
