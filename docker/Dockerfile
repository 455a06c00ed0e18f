# syntax=docker/dockerfile:1
# AMAN service image: build wheels in one stage, run as a non-root user in a slim one.
# Build from the repository root:  docker build -f docker/Dockerfile -t aman .

FROM python:3.11.11-slim-bookworm AS build
ENV PIP_NO_CACHE_DIR=1 PIP_DISABLE_PIP_VERSION_CHECK=1
WORKDIR /src
COPY pyproject.toml README.md ./
COPY app ./app
COPY planner ./planner
COPY weather ./weather
COPY radar_analysis ./radar_analysis
COPY benchmarks ./benchmarks
RUN pip wheel --wheel-dir /wheels .

FROM python:3.11.11-slim-bookworm AS runtime
ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    AMAN_DATA_DIR=/var/lib/aman \
    AMAN_HOST=0.0.0.0 \
    AMAN_PORT=8000 \
    AMAN_WORKERS=2 \
    AMAN_LOAD_DEMO=false \
    NUMBA_CACHE_DIR=/opt/aman/numba-cache
COPY --from=build /wheels /wheels
RUN pip install /wheels/*.whl && rm -rf /wheels \
    && groupadd --system --gid 10001 aman \
    && useradd --system --uid 10001 --gid aman --home-dir /var/lib/aman --create-home aman \
    && mkdir -p /opt/aman/numba-cache && chown aman:aman /opt/aman/numba-cache
USER 10001:10001
# the compiled kernels made once, in the image, by the service user (numba uses a cache only
# where it may write): a container's start loads them instead of compiling them
RUN python -c "from app.startup import warm_up_kernels; warm_up_kernels()"
WORKDIR /var/lib/aman
# made here so that a named volume mounted on it starts owned by the service user, not root
RUN mkdir -p /var/lib/aman/tracks
EXPOSE 8000
HEALTHCHECK --interval=15s --timeout=3s --start-period=30s --retries=3 \
    CMD ["python", "-c", "import urllib.request,sys; sys.exit(0 if urllib.request.urlopen('http://127.0.0.1:8000/healthz', timeout=2).status == 200 else 1)"]
# Migrations run once at start-up (under the start-up lock: app/startup.py); workers from
# AMAN_WORKERS. SIGTERM stops it within docker stop's 10 s (AMAN_SHUTDOWN_TIMEOUT_S +
# AMAN_JOB_STOP_GRACE_S); running jobs go back to the queue.
CMD ["aman", "serve"]
