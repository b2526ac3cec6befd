/* Memory of QEMU's mps2-an500 (ARM's MPS2 board with the AN500 Cortex-M7 image): 4 MiB of
   SSRAM at 0x0000_0000 holds the image, as flash would, and 4 MiB of SSRAM at 0x2000_0000 the
   statics and the stack. For a real board, copy its part's map here (for example an STM32F767:
   FLASH 2M at 0x0800_0000, RAM 512K at 0x2002_0000 after the 128K DTCM at 0x2000_0000). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM : ORIGIN = 0x20000000, LENGTH = 4M
}
