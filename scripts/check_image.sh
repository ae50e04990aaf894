#!/usr/bin/env bash
# Checks the controller image: links no heap or stdio functions, and fits its
# flash/RAM budget. With --no-float (the fixed-point images) it also requires
# that no floating-point instruction, register or soft-float/libm call is in
# the image. Usage: check_image.sh [--no-float] slosh_controller.elf
set -euo pipefail
no_float=0
if [ "${1:-}" = "--no-float" ]; then no_float=1; shift; fi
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
if [ "$no_float" = 1 ]; then
  # VFP data processing, loads/stores, moves and status access; soft-float and libm entry points.
  vfp=$(arm-none-eabi-objdump -d "$elf" | grep -E $'\t''v(add|sub|mul|div|mla|mls|nmul|fma|fms|sqrt|abs|neg|cmp|cmpe|cvt|ldr|str|ldm|stm|mov|mrs|msr|push|pop|sel|max|min|rint)' | head -5 || true)
  softfp=$(arm-none-eabi-nm "$elf" | awk '{print $NF}' | grep -E '^(__aeabi_[fd](add|sub|mul|div|cmp.*|2.*)|__aeabi_[ui]?[lu]?2[fd]|__(add|sub|mul|div)[sd]f3|sqrtf?|sinf?|cosf?|atan2f?|powf?|tanhf?)$' | head -5 || true)
  if [ -n "$vfp$softfp" ]; then
    echo "image uses floating point:"
    [ -n "$vfp" ] && echo "$vfp"
    [ -n "$softfp" ] && echo "$softfp"
    exit 1
  fi
  echo "no floating-point instruction or call"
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
