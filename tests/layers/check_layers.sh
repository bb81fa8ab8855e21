#!/usr/bin/env bash
# The layers and the core's modules, include by include. Every file of a core module includes the public headers
# (spin/MODULE/...) of its own module and of the modules it DEPENDS on in core/CMakeLists.txt, and private headers
# of its own folder only; render/ those of the modules spin_render links; app/cli/ those of the modules
# spinpaint-cli links (not editing, not jobs) and nothing of the editor (app/src/). No core file includes an
# OpenGL, GLFW, ImGui, GLM or OSMesa header, no renderer file a GLFW, ImGui or OSMesa one. A target's include
# path already stops most such includes at compile time; this names each one with its file and line, those a
# relative path would reach too.
#
# Usage: check_layers.sh SOURCE_DIR TABLE             check the tree
#        check_layers.sh --self-test SCRATCH_DIR      check that the check finds what it must, in a made-up tree
# TABLE (written by tests/CMakeLists.txt from the modules of core/CMakeLists.txt and the rules spin_layer() and
# spin_forbid() record) has one line per rule:
#   module NAME DEPENDENCY...                   the folder core/NAME and the modules it may include
#   layer FOLDER MODULE... [-- SEARCH_DIR...]   another folder, the modules it may include, and the folders
#                                               (beside its own) where its quoted includes may be found
#   forbid FOLDER REGEX                         <headers> no file under FOLDER may include
set -uo pipefail

# check SOURCE_DIR TABLE: prints one line per include that is not allowed; fails when there is any.
check() {
  local src=$1 table=$2 found=0
  local kind dir rest
  local -A forbid=()
  while read -r kind dir rest; do
    [ "$kind" = forbid ] && forbid[$dir]=$rest
  done < "$table"
  while read -r kind dir rest; do
    [ "$kind" = module ] || [ "$kind" = layer ] || continue
    local allowed=() search=()
    if [ "$kind" = module ]; then
      allowed=("$dir" $rest)
      search=("core/$dir/src")
      dir=core/$dir
    else
      local word in_search=0
      for word in $rest; do
        if [ "$word" = -- ]; then in_search=1
        elif [ $in_search = 1 ]; then search+=("$word")
        else allowed+=("$word")
        fi
      done
    fi
    if [ ! -d "$src/$dir" ]; then
      echo "$dir: no such folder"
      found=1
      continue
    fi
    local file line text name
    while IFS= read -r -d '' file; do
      local rel=${file#"$src"/}
      while IFS=: read -r line text; do
        [[ $text =~ include[[:space:]]*([\"\<])([^\"\>]+)[\"\>] ]] || continue
        local quote=${BASH_REMATCH[1]} close='"'
        name=${BASH_REMATCH[2]}
        [ "$quote" = '<' ] && close='>'
        local why=""
        if [[ $name == spin/* ]]; then
          if [[ $name =~ ^spin/([^/]+)/ ]]; then
            local module=${BASH_REMATCH[1]} ok=0 a
            for a in "${allowed[@]}"; do [ "$a" = "$module" ] && ok=1; done
            [ $ok = 1 ] || why="$dir may not include the $module module (it may include: ${allowed[*]})"
          else
            why="spin/ headers live in a module's folder (spin/MODULE/NAME.h)"
          fi
        elif [ "$quote" = '"' ]; then
          # A private header: beside the file or in the layer's own search folders, and inside the layer.
          local candidate="" s
          for s in "$(dirname "$rel")" "${search[@]}"; do
            if [ -f "$src/$s/$name" ]; then
              candidate=$(realpath -m --relative-to="$src" "$src/$s/$name")
              break
            fi
          done
          if [ -z "$candidate" ]; then
            why="not found beside it nor in ${search[*]:-its folder}"
          else
            local inside=0
            for s in "$dir" "${search[@]}"; do [[ $candidate == "$s"/* ]] && inside=1; done
            [ $inside = 1 ] || why="$candidate is a private header of another folder"
          fi
        else
          local f
          for f in "${!forbid[@]}"; do
            [[ $rel == "$f"/* && $name =~ ${forbid[$f]} ]] && why="nothing under $f includes such a header"
          done
        fi
        if [ -n "$why" ]; then
          echo "$rel:$line: #include $quote$name$close: $why"
          found=1
        fi
      done < <(grep -nE '^[[:space:]]*#[[:space:]]*include' "$file")
    done < <(find "$src/$dir" -type f \( -name '*.h' -o -name '*.cpp' -o -name '*.in' \) -print0 | sort -z)
  done < "$table"
  return $found
}

# A made-up tree of two modules, `low` and `high` above it, and a layer on top: the check must name exactly the
# three includes that are wrong and pass once they are gone.
self_test() {
  local t=$1
  rm -rf "$t"
  mkdir -p "$t/core/low/include/spin/low" "$t/core/low/src" "$t/core/high/include/spin/high" "$t/core/high/src" \
    "$t/top"
  printf '#pragma once\n' > "$t/core/low/include/spin/low/a.h"
  printf '#pragma once\n' > "$t/core/low/src/secret.h"
  printf '#include "spin/low/a.h"\n#include "secret.h"\n#include "spin/high/b.h"\n' > "$t/core/low/src/a.cpp"
  printf '#pragma once\n#include "spin/low/a.h"\n' > "$t/core/high/include/spin/high/b.h"
  printf '#include "spin/high/b.h"\n#include "../../low/src/secret.h"\n#include <vector>\n' > "$t/core/high/src/b.cpp"
  printf '#include "spin/high/b.h"\n#include <GLFW/glfw3.h>\n' > "$t/top/main.cpp"
  printf 'module low\nmodule high low\nlayer top low high\nforbid top ^(GLFW/|imgui)\n' > "$t/table"
  local out
  out=$(check "$t" "$t/table")
  local expected='core/low/src/a.cpp:3: #include "spin/high/b.h": core/low may not include the high module (it may include: low)
core/high/src/b.cpp:2: #include "../../low/src/secret.h": core/low/src/secret.h is a private header of another folder
top/main.cpp:2: #include <GLFW/glfw3.h>: nothing under top includes such a header'
  if [ "$out" != "$expected" ]; then
    printf 'check_layers self-test: expected\n%s\ngot\n%s\n' "$expected" "$out"
    return 1
  fi
  sed -i '3d' "$t/core/low/src/a.cpp"
  sed -i '2d' "$t/core/high/src/b.cpp"
  sed -i '2d' "$t/top/main.cpp"
  if ! out=$(check "$t" "$t/table"); then
    printf 'check_layers self-test: a clean tree fails:\n%s\n' "$out"
    return 1
  fi
  echo "check_layers self-test: the wrong includes are found, a clean tree passes"
}

if [ "${1:-}" = --self-test ]; then
  self_test "$2"
else
  if check "$1" "$2"; then echo "check_layers: every include runs downward"; else exit 1; fi
fi
