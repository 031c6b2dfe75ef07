# A server and a bots service on one network:  docker compose -f docker/compose.yaml up --build
services:
  server:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: interpose
    ports:
      - "7450:7450"
    stop_signal: SIGTERM
  bots:
    image: interpose
    depends_on:
      - server
    entrypoint: ["interpose-bots", "--host", "server", "--port", "7450", "--bots", "50", "--rate", "1", "--duration-ms", "15000"]
    restart: "no"
