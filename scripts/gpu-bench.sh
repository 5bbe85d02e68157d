#!/usr/bin/env bash
# GPU benchmark on a machine with a real NVIDIA GPU and a prebuilt binary:
#   scripts/gpu-bench.sh [path/to/rotorsweep]
# Checks for the Vulkan loader and NVIDIA's Vulkan ICD, lists the adapters, fails if
# the adapter is a CPU (llvmpipe/lavapipe), then runs `rotorsweep bench --backend gpu`
# on 10^7 trimmed hover designs (the CPU path on a 20,000-design prefix for the ratio
# and the differences), the built-in grids, and times `rotorsweep run` end to end on
# 1.2 x 10^8 and 10^9 trimmed designs.
set -uo pipefail
bin=${1:-target/release/rotorsweep}
root=$(cd "$(dirname "$0")/.." && pwd)

echo "== Vulkan loader"
if ldconfig -p 2>/dev/null | grep -q 'libvulkan.so.1'; then
  ldconfig -p | grep 'libvulkan.so.1' | head -n 1
else
  echo "MISSING: libvulkan.so.1 (install libvulkan1 or carry it)"; exit 2
fi
echo "== NVIDIA Vulkan ICD"
icd=""
for f in /usr/share/vulkan/icd.d/nvidia_icd*.json /etc/vulkan/icd.d/nvidia_icd*.json \
         /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd*.json; do
  [ -f "$f" ] && icd=$f && break
done
if [ -n "$icd" ]; then
  echo "$icd"; export VK_DRIVER_FILES=${VK_DRIVER_FILES:-$icd}
else
  echo "MISSING: no nvidia_icd.json found; wgpu would fall back to a CPU adapter"; exit 2
fi
command -v nvidia-smi >/dev/null && nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader

echo "== rotorsweep devices"
"$bin" devices || exit 2
if "$bin" devices | grep -q "no hardware adapter"; then
  echo "FAIL: the adapter auto picks is not a hardware GPU"; exit 3
fi

echo "== rotorsweep bench --backend gpu (10^7 trimmed hover designs)"
"$bin" bench "$root/sweeps/bench_10m_trimmed.toml" --backend gpu --cpu-designs 20000
echo "== built-in grids"
"$bin" bench --backend gpu
echo "== time to an FM map: rotorsweep run on 1.2 x 10^8 and 10^9 trimmed designs (device reductions)"
for s in big_hover_map gpu_hover_map_1e9; do
  out=$(mktemp -d)
  TIMEFORMAT="$s: %R s wall"
  time "$bin" run "$root/sweeps/$s.toml" --backend gpu --quiet --out "$out/$s" \
    && grep -E '"(designs|designs_per_s|peak_memory_mib)":' "$out/$s/summary.json"
  rm -rf "$out"
done
