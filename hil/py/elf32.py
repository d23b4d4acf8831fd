"""The ELF files of the Cortex-M3 images, read here (32-bit little-endian): section sizes and
symbol values, and the image's flash and RAM. Running arm-none-eabi-nm inside User-Mode Linux
costs seconds (the binary is paged in through hostfs); this costs a read of the file.
"""

from __future__ import annotations

import struct


class ElfError(RuntimeError):
    pass


def read(image: str) -> tuple[dict, dict]:
    """({section: size}, {symbol: value}) of a 32-bit little-endian ELF file."""
    with open(image, "rb") as f:
        elf = f.read()
    if elf[:6] != b"\x7fELF\x01\x01":
        raise ElfError(f"{image}: not a 32-bit little-endian ELF file")
    shoff, = struct.unpack_from("<I", elf, 0x20)
    shentsize, shnum, shstrndx = struct.unpack_from("<HHH", elf, 0x2E)
    shdrs = [struct.unpack_from("<IIIIIIIIII", elf, shoff + k * shentsize) for k in range(shnum)]

    def cstr(off: int) -> str:
        return elf[off:elf.index(b"\0", off)].decode()
    names_off = shdrs[shstrndx][4]
    sections = {cstr(names_off + h[0]): h[5] for h in shdrs}
    syms = {}
    for h in shdrs:
        if h[1] != 2:  # SHT_SYMTAB
            continue
        strtab_off = shdrs[h[6]][4]
        for k in range(h[5] // 16):
            name, value, _, info = struct.unpack_from("<IIIB", elf, h[4] + 16 * k)
            if name:
                # a Thumb function's value has bit 0 set; its address (as nm shows it) not
                syms[cstr(strtab_off + name)] = value & ~1 if info & 0xF == 2 else value
    return sections, syms


def symbols(image: str) -> dict:
    """Addresses of the image's symbols."""
    return read(image)[1]


def image_size(image: str) -> dict:
    """Flash and RAM of a flight image from its ELF (what arm-none-eabi-size -A shows): flash =
    code, constants and .data's load image; RAM = .data + .bss + .noinit + the main stack the
    linker script reserves (__StackLimit .. __StackTop)."""
    sec, syms = read(image)
    stack = syms["__StackTop"] - syms["__StackLimit"]
    text = sec.get(".text", 0) + sec.get(".ARM.exidx", 0)
    data, bss = sec.get(".data", 0), sec.get(".bss", 0) + sec.get(".noinit", 0)
    return {"flash_B": text + data, "ram_B": data + bss + stack, "data_B": data, "bss_B": bss,
            "stack_B": stack}

