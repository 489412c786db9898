/* STM32F405RG memory map (RM0090 sec. 2.3, DS8626 Fig. 18):
 *   Flash  1 MB    @ 0x08000000 (sectors 0-3 16 KB, 4 64 KB, 5-11 128 KB)
 *   SRAM1  112 KB  @ 0x20000000 \ contiguous 128 KB, on the bus matrix: CPU + DMA1/DMA2
 *   SRAM2   16 KB  @ 0x2001C000 /
 *   CCM     64 KB  @ 0x10000000   D-bus only: zero wait state for the CPU, NOT reachable by DMA
 * The control state (.ccmram) and the main/ISR stack live in CCM; DMA buffers stay in SRAM. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
  CCM   (rw)  : ORIGIN = 0x10000000, LENGTH = 64K
}
INCLUDE stm32f4_sections.ld
