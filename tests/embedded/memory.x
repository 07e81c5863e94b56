/* QEMU `-machine mps2-an386` (Arm MPS2 with the AN386 FPGA image, Cortex-M4F).
 * QEMU maps, for AN385/AN386 (hw/arm/mps2.c):
 *   0x00000000 .. 0x003fffff  ZBT SSRAM1, 4 MiB: the code memory, loaded by -kernel
 *   0x20000000 .. 0x203fffff  ZBT SSRAM2&3, 4 MiB: data
 *   0x21000000 .. 0x21ffffff  PSRAM, 16 MiB (unused here)
 * The real board has the same layout (AN386 application note, memory map).
 */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
