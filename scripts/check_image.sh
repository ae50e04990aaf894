#!/usr/bin/env bash
# Checks the controller image: links no heap or stdio functions, and fits its
# flash/RAM budget. Usage: check_image.sh slosh_controller.elf
set -euo pipefail
elf="$1"
TEXT_DATA_BUDGET=${TEXT_DATA_BUDGET:-65536}   # bytes of flash (text + data)
RAM_BUDGET=${RAM_BUDGET:-131072}              # bytes of RAM (data + bss, without the stack)
forbidden='^(malloc|free|calloc|realloc|_malloc_r|_free_r|printf|sprintf|snprintf|vprintf|puts|fprintf|_printf_r|_vfprintf_r|_sbrk|_sbrk_r)$'
bad=$(arm-none-eabi-nm --defined-only "$elf" | awk '{print $3}' | grep -E "$forbidden" || true)
undef=$(arm-none-eabi-nm --undefined-only "$elf" | awk '{print $2}' | grep -E "$forbidden" || true)
if [ -n "$bad$undef" ]; then
  echo "image links forbidden functions: $bad $undef"
  exit 1
fi
read -r text data bss _ < <(arm-none-eabi-size "$elf" | awk 'NR==2 {print $1, $2, $3}')
estack=$(arm-none-eabi-nm "$elf" | awk '$3=="_estack"{print $1}')
sstack=$(arm-none-eabi-nm "$elf" | awk '$3=="_sstack"{print $1}')
stack=$((16#$estack - 16#$sstack))
ram=$((data + bss - stack))
echo "image: text $text B, data $data B, bss $bss B (stack $stack B); flash text+data $((text + data)) B of $TEXT_DATA_BUDGET B, RAM $ram B of $RAM_BUDGET B"
if [ $((text + data)) -gt "$TEXT_DATA_BUDGET" ]; then echo "flash budget exceeded"; exit 1; fi
if [ "$ram" -gt "$RAM_BUDGET" ]; then echo "RAM budget exceeded"; exit 1; fi
echo "no malloc/free/printf linked; within budget"
