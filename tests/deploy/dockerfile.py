# Reads docker/Dockerfile and .dockerignore the way the Docker builder does, for the tests.
"""Just enough of Dockerfile and .dockerignore syntax for our own files:
stages (FROM ... AS name), build arguments (ARG before the first FROM with its default, ARG in a
stage taking it over or setting its own), instructions with backslash continuations and
comments, exec-form (JSON array) and shell-form arguments, COPY --from, and in a RUN the one
shell construct the Dockerfile branches with, `if [ "$ARG" = VALUE ]; then ...; fi`;
.dockerignore patterns with **, leading "!" exceptions, and a path excluded when it or any
parent folder matches (Docker's rule)."""

import json
import re
import shlex
from dataclasses import dataclass, field


@dataclass
class Instruction:
    keyword: str
    args: str

    def words(self):
        """Exec-form JSON array or shell-form words, as Docker would split them."""
        text = self.args.strip()
        if text.startswith("["):
            try:
                return json.loads(text)
            except json.JSONDecodeError:
                pass
        return shlex.split(text)


@dataclass
class Stage:
    base: str
    name: str
    instructions: list = field(default_factory=list)
    args: dict = field(default_factory=dict)  # the stage's ARGs with their defaults

    def all(self, keyword):
        return [i for i in self.instructions if i.keyword == keyword]

    def argValues(self, **build_args):
        """The stage's ARG values for a build given these --build-arg values."""
        unknown = set(build_args) - set(self.args)
        if unknown:
            raise ValueError(f"stage {self.name} declares no ARG {sorted(unknown)}")
        return {**self.args, **build_args}


def _argument(args):
    name, equals, default = args.partition("=")
    return name.strip(), (default.strip().strip('"') if equals else None)


def parseDockerfile(text):
    stages = []
    global_args = {}
    logical = []
    current = ""
    for raw in text.splitlines():
        stripped = raw.strip()
        if stripped.startswith("#") and not current:
            continue  # comments (and parser directives) between instructions
        if stripped.startswith("#"):
            continue  # Docker drops comment lines inside a continued instruction too
        if stripped.endswith("\\"):
            current += stripped[:-1] + " "
            continue
        current += stripped
        if current.strip():
            logical.append(current.strip())
        current = ""
    for line in logical:
        keyword, _, args = line.partition(" ")
        keyword = keyword.upper()
        if keyword == "FROM":
            words = args.split()
            name = words[2] if len(words) >= 3 and words[1].upper() == "AS" else str(len(stages))
            stages.append(Stage(base=words[0], name=name))
        elif not stages and keyword == "ARG":
            name, default = _argument(args)
            global_args[name] = default
        elif not stages:
            raise ValueError(f"{keyword} before the first FROM")
        else:
            stages[-1].instructions.append(Instruction(keyword, args.strip()))
            if keyword == "ARG":
                # Docker's rule: a stage sees a global ARG only when it declares it again.
                name, default = _argument(args)
                stages[-1].args[name] = default if default is not None else global_args.get(name)
    return stages


def copyFlags(instruction):
    """COPY/ADD flags (--from=build ...) and the remaining source and destination words."""
    words = instruction.words()
    flags = {}
    while words and words[0].startswith("--"):
        key, _, value = words.pop(0)[2:].partition("=")
        flags[key] = value
    return flags, words[:-1], words[-1]


_CONDITION = re.compile(r'if \[ "\$(\w+)" = (\w+) \];\s*then\s+(.*?);\s*fi\b')


def resolveConditions(run_args, arg_values):
    """The RUN's shell command with each `if [ "$ARG" = VALUE ]; then BODY; fi` replaced by its
    BODY when the ARG has that value, else by nothing."""
    def choose(match):
        name, value, body = match.groups()
        if name not in arg_values:
            raise ValueError(f"${name} is not an ARG of this stage")
        return body if arg_values[name] == value else ""
    return _CONDITION.sub(choose, run_args)


def aptInstallPackages(run_args, arg_values=None):
    """Package names of every `apt-get install` in one RUN's shell command, for a build with
    these ARG values (Stage.argValues)."""
    packages = []
    run_args = resolveConditions(run_args, arg_values or {})
    for command in re.split(r"&&|;|\|\|", run_args):
        words = shlex.split(command)
        if len(words) >= 2 and words[0] == "apt-get" and "install" in words:
            after = words[words.index("install") + 1:]
            packages += [w for w in after if not w.startswith("-")]
    return packages


class DockerIgnore:
    def __init__(self, text):
        self.rules = []
        for raw in text.splitlines():
            line = raw.strip()
            if not line or line.startswith("#"):
                continue
            exception = line.startswith("!")
            pattern = (line[1:] if exception else line).strip("/")
            self.rules.append((exception, self._regex(pattern)))

    @staticmethod
    def _regex(pattern):
        """Go's filepath.Match per path segment (* and ? stop at /), plus ** for any depth."""
        out = []
        for part in pattern.split("/"):
            if part == "**":
                out.append(None)
                continue
            segment, i = "", 0
            while i < len(part):
                c = part[i]
                if c == "*":
                    segment += "[^/]*"
                elif c == "?":
                    segment += "[^/]"
                elif c == "[":
                    end = part.index("]", i)
                    segment += "[" + part[i + 1:end].replace("!", "^", 1) + "]"
                    i = end
                else:
                    segment += re.escape(c)
                i += 1
            out.append(segment)
        regex = ""
        for n, segment in enumerate(out):
            if segment is None:
                regex += ".*" if n == len(out) - 1 else "(?:.*/)?"
            else:
                regex += segment + ("/" if n < len(out) - 1 else "")
        return re.compile("^" + regex + "$")

    def excludes(self, path):
        """True when the build context leaves this repository-relative path out: the last
        rule that matches the path or one of its parent folders decides (moby's matcher)."""
        parts = path.strip("/").split("/")
        candidates = ["/".join(parts[:n]) for n in range(1, len(parts) + 1)]
        excluded = False
        for exception, regex in self.rules:
            if any(regex.match(c) for c in candidates):
                excluded = not exception
        return excluded
