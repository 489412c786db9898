/* PIL variant for qemu-system-arm -M netduinoplus2 (QEMU 7.x): QEMU models no CCM at
 * 0x10000000 (an access bus-faults) but maps 192 KB of SRAM at 0x20000000. The "CCM" region
 * is therefore placed in the upper 64 KB of QEMU's SRAM, so the section layout (and the size
 * report's CCM column) is the same as the board image's. Not for real silicon. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
  CCM   (rw)  : ORIGIN = 0x20020000, LENGTH = 64K
}
INCLUDE stm32f4_sections.ld
