# The testbed on any machine with Docker: Debian 12 (the distribution `make setup` is written
# for), then exactly `make setup` (the Debian packages of the Makefile's APT_PACKAGES, the venv,
# the pinned Python packages of constraints.txt).
#   docker build -t mpf-testbed .
#   docker run --rm mpf-testbed make test
#   docker run --rm -v "$PWD/runs:/mpf/runs" mpf-testbed make demo
FROM debian:12
ENV DEBIAN_FRONTEND=noninteractive MUJOCO_GL=egl
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends make python3 python3-venv \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /mpf
COPY . .
RUN make setup && rm -rf /var/lib/apt/lists/* /root/.cache/pip
CMD ["make", "test"]
