# Runs the vergence server in a container: `--profile sim` on the simulated rig (no devices),
# `--profile hardware` with the two webcams and the Maestro passed through. From docker/:
#   docker compose --profile sim up --build
#   docker compose --profile hardware up --build -d
# The dashboard is then at http://127.0.0.1:8080 on the host, and only there: publishing the
# port on another address lets anyone who reaches it move the head (docs/deployment.md).

x-vergence: &vergence
  # The lean image by default: V4L2 webcams and http:// MJPEG (IP) cameras. For rtsp://,
  # https:// or video-file cameras, build the one with OpenCV's videoio: in docker/.env
  #   VERGENCE_VIDEOIO=ON
  #   VERGENCE_IMAGE=vergence:videoio
  # (a lean image refuses such a camera at start, naming the key).
  build:
    context: ..
    dockerfile: docker/Dockerfile
    args:
      VERGENCE_VIDEOIO: ${VERGENCE_VIDEOIO:-OFF}
  image: ${VERGENCE_IMAGE:-vergence:latest}
  # tini as PID 1: signals reach the server and it puts the servos in their on_exit state.
  init: true
  restart: unless-stopped
  stop_grace_period: 10s
  ports:
    - "127.0.0.1:8080:8080"
  # The image root is read-only; what must outlive the container (calibration, recordings, a
  # generated token) goes to state.dir, /var/lib/vergence, a named volume (docs/deployment.md).
  read_only: true
  tmpfs:
    - /tmp
  security_opt:
    - no-new-privileges:true
  cap_drop:
    - ALL
  # The container binds 0.0.0.0 inside, so the server needs an access token. By default it makes
  # one at the first start in its state folder (config: http.token_file "token" under state.dir)
  # and shows it once in `docker compose logs`; VERGENCE_TOKEN in docker/.env chooses it instead.
  environment:
    VERGENCE_TOKEN: ${VERGENCE_TOKEN:-}

services:
  vergence-sim:
    <<: *vergence
    profiles: ["sim"]
    volumes:
      - ${VERGENCE_SIM_CONFIG:-../config/container-sim.json}:/etc/vergence/config.json:ro
      - vergence-sim-state:/var/lib/vergence

  vergence:
    <<: *vergence
    profiles: ["hardware"]
    volumes:
      # Edit the host's file and restart the container; the server reads it once at start.
      - ${VERGENCE_CONFIG:-../config/container.json}:/etc/vergence/config.json:ro
      - vergence-state:/var/lib/vergence
    # Host path on the left, the name config/container.json uses on the right. Two identical
    # webcams: give the left side as /dev/v4l/by-path/... so left and right never swap; the
    # Maestro: /dev/maestro once docker/99-maestro.rules is installed on the host.
    devices:
      - ${VERGENCE_LEFT_CAMERA:-/dev/video0}:/dev/video0
      - ${VERGENCE_RIGHT_CAMERA:-/dev/video2}:/dev/video2
      - ${VERGENCE_MAESTRO:-/dev/ttyACM0}:/dev/maestro
    # Device nodes keep the host's group ids; the image's video/dialout may number them
    # differently. Find yours with `getent group video dialout` (Debian: 44 and 20).
    group_add:
      - ${VIDEO_GID:-44}
      - ${DIALOUT_GID:-20}

# Named volumes for state.dir: kept across `docker compose down` and image rebuilds (removed
# only by `down --volumes`). The simulated rig has its own, so its calibration never reaches the
# real head's.
volumes:
  vergence-state:
  vergence-sim-state:
