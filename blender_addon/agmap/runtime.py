"""The agmap binary the addon runs and the option table it reports (`agmap manifest-schema`),
found once and again whenever the binary path in the preferences changes."""

import json
import os
import subprocess

import bpy

from . import exchange

ADDON_DIR = os.path.dirname(os.path.abspath(__file__))

state = {"binary": None, "looked": [], "specs": {}, "problem": None, "key": None, "threads_bake": False,
         "threads_batch": False}


def preferences(context=None):
    context = context or bpy.context
    addon = context.preferences.addons.get(__package__)
    return addon.preferences if addon is not None else None


def locate(context=None):
    """(binary or None, the places looked at)."""
    prefs = preferences(context)
    pref_path = bpy.path.abspath(prefs.binary_path) if prefs is not None and prefs.binary_path else ""
    return exchange.find_binary(exchange.binary_candidates(pref_path, addon_dir=ADDON_DIR))


def refresh(context=None):
    """Finds the binary and reads its option table; True when either changed since last time."""
    binary, looked = locate(context)
    key = (binary, os.path.getmtime(binary) if binary else None)
    state["looked"] = looked
    if key == state["key"]:
        return False
    state.update(binary=binary, key=key, specs={}, problem=None, threads_bake=False, threads_batch=False)
    if binary is None:
        state["problem"] = "agmap was not found; looked in: " + "; ".join(looked)
        return True
    try:
        run = subprocess.run([binary, "manifest-schema"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, timeout=30)
        if run.returncode != 0:
            raise ValueError(run.stderr.strip() or "exit code %d" % run.returncode)
        state["specs"] = exchange.option_specs(json.loads(run.stdout))
        # --threads is newer than the option table; pass it only to the commands that take it.
        for command in ("bake", "batch"):
            text = subprocess.run([binary, command, "--help"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  text=True, timeout=30).stdout
            state["threads_" + command] = "--threads" in text
    except (OSError, ValueError, subprocess.TimeoutExpired) as e:
        state["problem"] = "%s manifest-schema failed: %s" % (binary, e)
    return True
