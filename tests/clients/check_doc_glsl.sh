#!/usr/bin/env bash
# Compiles and links the two GLSL blocks of docs/vat.md (vertex, then fragment) with glslang as
# GLSL ES 3.00, behind the declarations three.js's ShaderMaterial adds with glslVersion GLSL3
# (WebGLProgram.js: #version 300 es, precision, the matrices, position/normal/uv, and
# linearToOutputTexel). Usage: check_doc_glsl.sh docs/vat.md
set -euo pipefail
doc=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
awk -v dir="$work" '/^```glsl$/ { n++; inside = 1; next } /^```$/ { inside = 0 } inside { print > (dir "/block" n) }' "$doc"
[ -s "$work/block1" ] && [ -s "$work/block2" ] || { echo "FAIL: $doc has no vertex and fragment glsl blocks"; exit 1; }
common='#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;'
{ echo "$common"
  echo 'uniform mat4 modelMatrix, modelViewMatrix, projectionMatrix, viewMatrix;'
  echo 'uniform mat3 normalMatrix;'
  echo 'in vec3 position;'
  echo 'in vec3 normal;'
  echo 'in vec2 uv;'
  cat "$work/block1"; } > "$work/vat.vert"
{ echo "$common"
  echo 'vec4 linearToOutputTexel(vec4 value) { return value; }'
  cat "$work/block2"; } > "$work/vat.frag"
glslangValidator "$work/vat.vert"
glslangValidator "$work/vat.frag"
glslangValidator -l "$work/vat.vert" "$work/vat.frag"
echo "ok   $doc: the vertex and fragment shaders compile and link as GLSL ES 3.00"
