# A small evaluator of udev rules files against a saved `udevadm info` dump (no udev needed).
"""Evaluates the subset of udev(7) our rules use against a recorded device.

A dump file holds what two commands print for one device node:
  udevadm info --query=all --name=/dev/ttyACM0        (P:, N:, E: KEY=value lines)
  udevadm info --attribute-walk --name=/dev/ttyACM0   ("looking at device ..." blocks)

Semantics kept from udev, since they decide whether a rule can ever match on real hardware:
  - KERNEL, SUBSYSTEM, DRIVER and ATTR{} match the device itself;
  - KERNELS, SUBSYSTEMS, DRIVERS and ATTRS{} of one rule must all match one single device
    of the walk (the device itself or one parent), never a mix of two parents;
  - an ATTR{}/ATTRS{} key, == or !=, fails on a device without that attribute (udev's
    token_match_attribute); a missing ENV{} property compares as the empty string;
  - ENV{} matches the properties, including those set by earlier rules;
  - patterns are shell globs with "|" separating alternatives; trailing whitespace of a sysfs
    value is ignored unless the pattern has some;
  - GOTO jumps forward to its LABEL.
Anything outside this subset (PROGRAM, IMPORT, TEST, ...) raises, so a rule this evaluator
does not understand cannot pass silently.
"""

import fnmatch
import re
from dataclasses import dataclass, field

_KEY = re.compile(r'\s*([A-Z_]+)(?:\{([^}]*)\})?\s*(==|!=|\+=|-=|:=|=)\s*"((?:[^"\\]|\\.)*)"\s*(,|$)')
_DEVICE_KEYS = {"KERNEL", "SUBSYSTEM", "DRIVER", "ATTR"}
_PARENT_KEYS = {"KERNELS": "KERNEL", "SUBSYSTEMS": "SUBSYSTEM", "DRIVERS": "DRIVER", "ATTRS": "ATTR"}
_ASSIGN_KEYS = {"ENV", "SYMLINK", "GROUP", "MODE", "OWNER", "TAG", "GOTO"}


@dataclass
class Device:
    """One device of the attribute walk: its KERNEL, SUBSYSTEM, DRIVER and ATTR{} values."""
    keys: dict = field(default_factory=dict)
    attrs: dict = field(default_factory=dict)


@dataclass
class Dump:
    action: str
    properties: dict
    walk: list  # walk[0] is the device, then its parents upwards


@dataclass
class Result:
    env: dict
    symlinks: list = field(default_factory=list)
    group: str = None
    mode: str = None
    owner: str = None
    tags: list = field(default_factory=list)


@dataclass
class Key:
    name: str
    attr: str
    op: str
    value: str


def parseDump(text, action="add"):
    properties = {}
    walk = []
    current = None
    for raw in text.splitlines():
        line = raw.strip()
        if line.startswith("E: ") and "=" in line:
            k, v = line[3:].split("=", 1)
            properties[k] = v
        elif line.startswith("looking at device") or line.startswith("looking at parent device"):
            current = Device()
            walk.append(current)
        elif current is not None and line:
            m = re.match(r'([A-Z]+)(?:\{([^}]*)\})?=="(.*)"$', line)
            if not m:
                continue
            name, attr, value = m.groups()
            name = _PARENT_KEYS.get(name, name)  # parents print KERNELS==, ATTRS{}== ...
            if name == "ATTR":
                current.attrs[attr] = value
            else:
                current.keys[name] = value
    if not walk:
        raise ValueError("no 'looking at device' block in the dump")
    return Dump(action=action, properties=properties, walk=walk)


def parseRules(text):
    """Returns a list of rules, each a list of Key; continuation lines are joined."""
    rules = []
    joined = re.sub(r"\\\n", "", text)
    for lineno, raw in enumerate(joined.splitlines(), 1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        keys, pos = [], 0
        while pos < len(line):
            m = _KEY.match(line, pos)
            if not m:
                raise ValueError(f"line {lineno}: cannot parse at {line[pos:]!r}")
            name, attr, op, value, _ = m.groups()
            keys.append(Key(name, attr, op, value))
            pos = m.end()
        rules.append(keys)
    return rules


def _globMatch(pattern, value):
    if value is None:
        return False
    for alternative in pattern.split("|"):
        candidate = value if alternative != alternative.rstrip() else value.rstrip()
        if fnmatch.fnmatchcase(candidate, alternative):
            return True
    return False


def _matches(key, value):
    if value is None:
        return False
    found = _globMatch(key.value, value)
    return found if key.op == "==" else not found


def _deviceValue(device, key):
    return device.attrs.get(key.attr) if key.name == "ATTR" else device.keys.get(key.name)


def _matchRule(keys, dump, env):
    parent_keys = []
    for key in keys:
        if key.op not in ("==", "!="):
            continue
        if key.name == "ACTION":
            if not _matches(key, dump.action):
                return False
        elif key.name == "ENV":
            if not _matches(key, env.get(key.attr, "")):
                return False
        elif key.name in _DEVICE_KEYS:
            if not _matches(key, _deviceValue(dump.walk[0], key)):
                return False
        elif key.name in _PARENT_KEYS:
            parent_keys.append(Key(_PARENT_KEYS[key.name], key.attr, key.op, key.value))
        else:
            raise ValueError(f"match key {key.name} is outside what this evaluator knows")
    if not parent_keys:
        return True
    return any(all(_matches(k, _deviceValue(device, k)) for k in parent_keys) for device in dump.walk)


def _assign(key, result):
    if key.name == "ENV":
        result.env[key.attr] = key.value
    elif key.name == "SYMLINK":
        if key.op == "=":
            result.symlinks = []
        result.symlinks.extend(key.value.split())
    elif key.name == "TAG":
        result.tags.append(key.value)
    elif key.name in ("GROUP", "MODE", "OWNER"):
        setattr(result, key.name.lower(), key.value)


def evaluate(rules, dump):
    result = Result(env=dict(dump.properties))
    skip_to = None
    for keys in rules:
        label = next((k.value for k in keys if k.name == "LABEL"), None)
        if skip_to is not None:
            if label == skip_to:
                skip_to = None
            continue
        if label is not None:
            continue
        for key in keys:
            if key.op not in ("==", "!=") and key.name not in _ASSIGN_KEYS:
                raise ValueError(f"assignment key {key.name} is outside what this evaluator knows")
        if not _matchRule(keys, dump, result.env):
            continue
        for key in keys:
            if key.name == "GOTO":
                skip_to = key.value
            elif key.op not in ("==", "!="):
                _assign(key, result)
    if skip_to is not None:
        raise ValueError(f"GOTO {skip_to} has no LABEL after it")
    return result
