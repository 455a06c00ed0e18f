# AMAN + PostgreSQL 16.  From the repository root:  docker compose -f docker/compose.yaml up
name: aman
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
    command: ["aman", "serve", "--host", "0.0.0.0"]
    ports:
      - "8000:8000"
    restart: unless-stopped

volumes:
  aman-db:
