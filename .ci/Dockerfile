# Debian 12, as CI has it: .ci/setup installs the Debian packages fsiv needs and builds,
# so a user on another distribution runs the README's two commands inside it.
#   docker build -f .ci/Dockerfile -t fsiv .     # from the top folder (BuildKit reads .ci/Dockerfile.dockerignore)
#   docker run --rm fsiv                                    # the tests (ctest -LE long)
#   docker run --rm -v "$PWD/out:/out" -w /out fsiv /fsiv/build/compare/fsiv pair \
#       /fsiv/data/scenes/cavity_elastic_wall.toml --set grid.nx=51 --set grid.ny=51    # the main job, into ./out
FROM debian:12
WORKDIR /fsiv
COPY . .
RUN .ci/setup && rm -rf /var/lib/apt/lists/*
CMD ["ctest", "--test-dir", "build", "-LE", "long", "--output-on-failure", "-j", "2"]
