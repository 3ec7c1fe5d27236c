/* SPDX-License-Identifier: Apache-2.0 */
/* QEMU's mps2-an500 (Cortex-M7): ZBT SSRAM1 at 0 holds the code and the
   vector table (the "flash" of a real part), SSRAM2/3 at 0x20000000 the data
   and the stack. No heap: nothing here for one, and malloc/new fail the link
   (CMakeLists.txt, --wrap). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(Reset_Handler)
_stack_size = 64K;

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > FLASH
  .text : { *(.text*) *(.glue_7*) *(.vfp11_veneer) *(.v4_bx) } > FLASH
  .rodata : { *(.rodata*) } > FLASH
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH
  .init_array : {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH
  .data : {
    __data_start = .;
    *(.data*)
    . = ALIGN(8);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);
  .bss (NOLOAD) : {
    __bss_start = .;
    *(.bss*) *(COMMON)
    . = ALIGN(8);
    __bss_end = .;
  } > RAM
  .stack (NOLOAD) : {
    . = ALIGN(8);
    __stack_bottom = .;
    . += _stack_size;
    __stack_top = .;
  } > RAM
}
