/* Section layout shared by the board and the PIL image (MEMORY comes from the includer). */
ENTRY(Reset_Handler)

/* Main stack (thread mode before the scheduler-less main loop, and every ISR: MSP only). */
_qc_stack_size = DEFINED(_qc_stack_size) ? _qc_stack_size : 16K;

SECTIONS
{
  .isr_vector ORIGIN(FLASH) :
  {
    KEEP(*(.isr_vector))
  } > FLASH

  .text :
  {
    . = ALIGN(4);
    *(.text .text.*)
    *(.rodata .rodata.*)
    KEEP(*(.init))
    KEEP(*(.fini))
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  .preinit_array :
  {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array*))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } > FLASH
  .init_array :
  {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array*))
    PROVIDE_HIDDEN(__init_array_end = .);
  } > FLASH
  .fini_array :
  {
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array*))
    PROVIDE_HIDDEN(__fini_array_end = .);
  } > FLASH

  /* ---- CCM: stack first (an overflow runs off the bottom of CCM and faults instead of
   *      silently corrupting the control state), then the control objects. */
  .stack (NOLOAD) : ALIGN(8)
  {
    _sstack = .;
    . = . + _qc_stack_size;
    . = ALIGN(8);
    _estack = .;
  } > CCM

  .ccmdata : ALIGN(4)
  {
    _sccmdata = .;
    *(.ccmdata .ccmdata.*)
    . = ALIGN(4);
    _eccmdata = .;
  } > CCM AT > FLASH
  _siccmdata = LOADADDR(.ccmdata);

  .ccmram (NOLOAD) : ALIGN(4)
  {
    _sccmram = .;
    *(.ccmram .ccmram.*)
    . = ALIGN(4);
    _eccmram = .;
  } > CCM

  /* ---- SRAM (DMA-reachable): initialised data, zeroed data, DMA buffers, no-init record. */
  .data : ALIGN(4)
  {
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > FLASH
  _sidata = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    _sbss = .;
    __bss_start__ = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    _ebss = .;
    __bss_end__ = .;
  } > RAM

  .dma_buffers (NOLOAD) : ALIGN(4)
  {
    *(.dma_buffers .dma_buffers.*)
    . = ALIGN(4);
  } > RAM

  /* Survives a reset (not zeroed by the startup code): the last fault record. */
  .noinit (NOLOAD) : ALIGN(4)
  {
    *(.noinit .noinit.*)
    . = ALIGN(4);
  } > RAM

  /* No heap: end/_end mark the end of used SRAM only (nothing may call _sbrk; the link
   * check in cmake/Stm32Firmware.cmake enforces that). */
  PROVIDE(end = .);
  PROVIDE(_end = .);

  /DISCARD/ : { *(.ARM.attributes.discard) }
}
