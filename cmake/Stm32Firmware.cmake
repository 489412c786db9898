# Helpers for the STM32F405 images (cross builds only).
#   qc_stm32_image(<target> LINKER_SCRIPT <file>)
# adds to an executable target: the linker script and map file, the heap poison (--wrap of
# every allocator entry point onto undefined __wrap_* symbols: any use fails the link), and
# post-build steps: .bin + .hex, a symbol check (nm) that fails on malloc/_sbrk/operator new,
# and the size report (flash / RAM / CCM used vs available).
set(QC_LINKER_DIR ${PROJECT_SOURCE_DIR}/linker)
set(QC_HEAP_SYMBOLS malloc free calloc realloc memalign _malloc_r _free_r _calloc_r _realloc_r
    _memalign_r _sbrk _sbrk_r
    _Znwj _Znaj _ZnwjRKSt9nothrow_t _ZnajRKSt9nothrow_t _ZnwjSt11align_val_t _ZnajSt11align_val_t)

function(qc_stm32_image target)
  cmake_parse_arguments(ARG "" "LINKER_SCRIPT" "" ${ARGN})
  set(elf $<TARGET_FILE:${target}>)
  set(base ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${target})
  set_target_properties(${target} PROPERTIES SUFFIX ".elf" LINK_DEPENDS
    "${ARG_LINKER_SCRIPT};${QC_LINKER_DIR}/stm32f4_sections.ld")
  set(wraps "")
  foreach(s IN LISTS QC_HEAP_SYMBOLS)
    list(APPEND wraps "-Wl,--wrap=${s}")
  endforeach()
  target_link_options(${target} PRIVATE
    -T${ARG_LINKER_SCRIPT} -L${QC_LINKER_DIR}
    -Wl,-Map=${base}.map,--cref -Wl,--gc-sections -Wl,--no-warn-rwx-segments
    ${wraps})
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary ${elf} ${base}.bin
    COMMAND ${CMAKE_OBJCOPY} -O ihex ${elf} ${base}.hex
    COMMAND ${CMAKE_COMMAND} -DELF=${elf} -DNM=${CMAKE_NM} -DSIZE=${CMAKE_SIZE}
            "-DHEAP_SYMBOLS=${QC_HEAP_SYMBOLS}" -DREPORT=${base}.size.txt
            -P ${PROJECT_SOURCE_DIR}/cmake/Stm32PostLink.cmake
    BYPRODUCTS ${base}.bin ${base}.hex ${base}.map ${base}.size.txt
    COMMENT "${target}: bin/hex, heap check, size report"
    VERBATIM)
endfunction()

# qc_stm32_flash_targets(<image target>): flash (OpenOCD + ST-Link), flash-stlink (st-flash),
# flash-dfu (dfu-util). Each prints the exact command and fails clearly if the tool is missing.
function(qc_stm32_flash_targets target)
  set(elf ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${target}.elf)
  set(bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${target}.bin)
  set(script ${PROJECT_SOURCE_DIR}/cmake/Stm32Flash.cmake)
  add_custom_target(flash
    COMMAND ${CMAKE_COMMAND} -DTOOL=openocd
            "-DARGS=-f;interface/stlink.cfg;-f;target/stm32f4x.cfg;-c;program ${elf} verify reset exit"
            -P ${script}
    DEPENDS ${target} USES_TERMINAL VERBATIM)
  add_custom_target(flash-stlink
    COMMAND ${CMAKE_COMMAND} -DTOOL=st-flash "-DARGS=write;${bin};0x08000000" -P ${script}
    DEPENDS ${target} USES_TERMINAL VERBATIM)
  add_custom_target(flash-dfu
    COMMAND ${CMAKE_COMMAND} -DTOOL=dfu-util "-DARGS=-a;0;-s;0x08000000:leave;-D;${bin}" -P ${script}
    DEPENDS ${target} USES_TERMINAL VERBATIM)
endfunction()
