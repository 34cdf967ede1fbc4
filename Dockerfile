# granflow in a container: the README's set-up command, then the reproduction as the default command.
#   docker build -t granflow .
#   docker run --rm -v "$PWD/results:/granflow/results" granflow          # snakemake -j2 into ./results
#   docker run --rm granflow pytest                                      # the tests
FROM python:3.11-slim
# git: the provenance attribute git_commit of every result file (granflow.io.git_commit)
RUN apt-get update && apt-get install -y --no-install-recommends git && rm -rf /var/lib/apt/lists/*
WORKDIR /granflow
COPY . .
RUN pip install -e ".[test]"
CMD ["snakemake", "-j2"]
