#!/usr/bin/env bash
# cmake --install into a fresh prefix, then a project outside the tree (tests/install/outside)
# configured with find_package(pushtamp), built against the installed libraries alone and run
# without any PUSHTAMP_* variable. passes only when the installed headers hold no internal one
# and include nothing that was not installed, the static libraries and the plugin are there, and the program
# rendered, pushed and planned with the installed assets, shaders and torch plugin.
#   install.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build="$1"
src="$2"
t0=$SECONDS
work="$(mktemp -d "${TMPDIR:-/tmp}/pushtamp_install.XXXXXX")"
prefix="$work/prefix"
fail() {
  echo "FAIL: $*" >&2
  echo "work in $work" >&2
  exit 1
}
cmake --install "$build" --prefix "$prefix" >"$work/install.log" 2>&1 || { tail -20 "$work/install.log" >&2; fail "cmake --install"; }

# the headers: public ones only, and every engine header they include is there too
inc="$prefix/include"
[ -f "$inc/engine/hybrid/hybrid_planner.h" ] || fail "no engine/hybrid/hybrid_planner.h under $inc"
leaked="$(cd "$inc" && find . -path '*/internal/*' -o -path '*/torch/*' -o -name '*_impl.h')"
[ -z "$leaked" ] || fail "internal headers installed: $leaked"
missing="$(cd "$inc" && grep -rhoE '#include "engine/[^"]+"' . | sed 's/#include "//; s/"$//' | sort -u |
           while read -r h; do [ -f "$h" ] || echo "$h"; done)"
[ -z "$missing" ] || fail "installed headers include headers that were not installed: $missing"
libs=("$prefix"/lib/libpushtamp_*.a)
((${#libs[@]} >= 18)) || fail "expected the engine's 18 static libraries (and ros's), found ${#libs[@]}"
[ -f "$prefix/lib/pushtamp/libpushtamp_rl_torch.so" ] || fail "no torch plugin"
[ -f "$prefix/lib/cmake/pushtamp/pushtamp-config.cmake" ] || fail "no cmake package"
echo "installed ${#libs[@]} libraries, $(find "$inc" -name '*.h' | wc -l) headers, $(du -sh "$prefix/share/pushtamp" | cut -f1) of assets and shaders"

# the outside project: nothing from this build but the prefix (the same linker as the build, if any)
linker=()
command -v mold >/dev/null && linker=(-DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=mold)
cmake -S "$src/tests/install/outside" -B "$work/outside" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" "${linker[@]}" >"$work/configure.log" 2>&1 ||
  { tail -30 "$work/configure.log" >&2; fail "the outside project did not configure"; }
cmake --build "$work/outside" >"$work/build.log" 2>&1 || { tail -30 "$work/build.log" >&2; fail "the outside project did not build"; }
echo "outside project configured and built in $((SECONDS - t0)) s"

# run with the source tree's assets out of reach: no PUSHTAMP_* in the environment
out="$(cd "$work" && env -u PUSHTAMP_ASSETS -u PUSHTAMP_SHADERS -u PUSHTAMP_RL_TORCH_PLUGIN "$work/outside/outside")" ||
  fail "the outside program failed: $out"
echo "$out"
python3 - "$prefix" "$out" <<'PY' || fail "the outside program's result is wrong"
import json, sys
prefix, r = sys.argv[1], json.loads(sys.argv[2])
checks = {
    "assets from the install": r["asset_root"] == prefix + "/share/pushtamp/assets",
    "shaders from the install": r["shader_root"] == prefix + "/share/pushtamp/shaders",
    "torch plugin from the install": r["torch_plugin"] == prefix + "/lib/pushtamp/libpushtamp_rl_torch.so",
    "3 cubes": r["blocks"] == 3,
    "an observation with the cubes in it": r["object_cells"] > 0,
    "a learned push": r["pushes"] == 1,
    "a plan of a pick and a place per cube": r["solved"] and r["steps"] == 6,
}
for what, ok in checks.items():
    print(("ok   " if ok else "FAIL ") + what)
sys.exit(0 if all(checks.values()) else 1)
PY
rm -rf "$work"
echo "PASS in $((SECONDS - t0)) s"
