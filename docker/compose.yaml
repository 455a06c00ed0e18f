# AMAN: two app replicas behind nginx, on PostgreSQL 16.  From the repository root:
#   docker compose -f docker/compose.yaml up --build      then http://127.0.0.1:8000
# The replicas share everything through the database (jobs queue, schedules, caches checked
# against it): either answers any request, and a job of one that dies is taken by the other.
name: aman

x-app: &app
  build:
    context: ..
    dockerfile: docker/Dockerfile
  depends_on:
    db:
      condition: service_healthy
  environment:
    AMAN_DATABASE_URL: postgresql+psycopg://aman:aman@db:5432/aman
    AMAN_API_KEYS: ${AMAN_API_KEYS:-{}}
    AMAN_WORKERS: ${AMAN_WORKERS:-2}
    AMAN_LOAD_DEMO: ${AMAN_LOAD_DEMO:-false}
    AMAN_MAX_UPLOAD_MB: ${AMAN_MAX_UPLOAD_MB:-100}
    AMAN_JOB_STALE_S: ${AMAN_JOB_STALE_S:-60}
    # the day-partitioned track store is files, not rows: both replicas mount one volume
    AMAN_TRACK_STORE_DIR: /var/lib/aman/tracks
    # only the proxy reaches the replicas: trust its X-Forwarded-* headers
    FORWARDED_ALLOW_IPS: "*"
  command: ["aman", "serve", "--host", "0.0.0.0"]
  volumes:
    - aman-tracks:/var/lib/aman/tracks
  expose:
    - "8000"
  restart: unless-stopped

services:
  db:
    image: postgres:16.6-bookworm
    environment:
      POSTGRES_USER: aman
      POSTGRES_PASSWORD: aman
      POSTGRES_DB: aman
    volumes:
      - aman-db:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U aman -d aman"]
      interval: 5s
      timeout: 3s
      retries: 20
    restart: unless-stopped

  app:
    <<: *app
    hostname: app1  # recorded on the jobs it runs (owner host:pid)

  app2:
    <<: *app
    hostname: app2

  proxy:
    image: nginx:1.27.3-alpine
    depends_on:
      app:
        condition: service_healthy
      app2:
        condition: service_healthy
    volumes:
      - ./nginx.conf:/etc/nginx/nginx.conf:ro
    ports:
      - "8000:8080"
    healthcheck:
      test: ["CMD-SHELL", "wget -q -O /dev/null http://127.0.0.1:8080/healthz || exit 1"]
      interval: 15s
      timeout: 3s
      retries: 3
    restart: unless-stopped

volumes:
  aman-db:
  aman-tracks:
