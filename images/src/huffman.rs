//! OpenEXR's static Huffman coder, decoding side, as used for PIZ and for DWA's AC stream.
//! Learned from OpenEXRCore internal_huf.c: the 20-byte header (min symbol, max symbol,
//! table length, bit count, reserved), the packed code-length table with its zero-run
//! codes, the canonical code assignment, and the run-length symbol (the maximum symbol).

use crate::Fault;

/// Code lengths 59..=62 stand for 2..=5 unused symbols; 63 is followed by an 8-bit count
/// of 6.. =261 unused symbols (internal_huf.c: SHORT_ZEROCODE_RUN, LONG_ZEROCODE_RUN).
const SHORT_ZERO_RUN: u64 = 59;
const LONG_ZERO_RUN: u64 = 63;
const MAX_LENGTH: usize = 58;
const SYMBOLS: usize = (1 << 16) + 1;

/// Reads bits most significant first.
struct Bits<'a> {
    bytes: &'a [u8],
    /// Position in bits.
    pos: usize,
    /// One past the last bit that may be read.
    end: usize,
}

impl Bits<'_> {
    fn read(&mut self, n: usize) -> Option<u64> {
        if self.pos + n > self.end {
            return None;
        }
        let mut value = 0;
        for _ in 0..n {
            let bit = (self.bytes[self.pos / 8] >> (7 - self.pos % 8)) & 1;
            value = (value << 1) | u64::from(bit);
            self.pos += 1;
        }
        Some(value)
    }
}

/// A canonical code, for lookup by (length, code value).
struct Code {
    /// Per length: the numerically lowest code, and where its symbols start in `symbols`.
    first: [u64; MAX_LENGTH + 1],
    start: [usize; MAX_LENGTH + 1],
    count: [usize; MAX_LENGTH + 1],
    /// Symbols ordered by length, then by symbol value (the order codes were assigned).
    symbols: Vec<u32>,
}

impl Code {
    /// Canonical codes as internal_huf.c assigns them: longer codes take the numerically
    /// lower values; within one length, codes increase with the symbol value.
    fn from_lengths(lengths: &[u8]) -> Result<Code, Fault> {
        let mut count = [0usize; MAX_LENGTH + 1];
        for &l in lengths.iter().filter(|&&l| l > 0) {
            count[usize::from(l)] += 1;
        }
        let mut first = [0u64; MAX_LENGTH + 1];
        let mut next = 0u64;
        for l in (1..=MAX_LENGTH).rev() {
            first[l] = next;
            next = (next + count[l] as u64) >> 1;
        }
        let mut start = [0usize; MAX_LENGTH + 1];
        let mut total = 0;
        for l in 1..=MAX_LENGTH {
            start[l] = total;
            total += count[l];
            if first[l] + count[l] as u64 > 1 << l {
                return Err(Fault::Invalid("Huffman code lengths oversubscribed".into()));
            }
        }
        let mut symbols = vec![0u32; total];
        let mut filled = start;
        for (symbol, &l) in lengths.iter().enumerate().filter(|(_, &l)| l > 0) {
            symbols[filled[usize::from(l)]] = symbol as u32;
            filled[usize::from(l)] += 1;
        }
        Ok(Code {
            first,
            start,
            count,
            symbols,
        })
    }

    fn next_symbol(&self, bits: &mut Bits) -> Option<u32> {
        let mut code = 0u64;
        for l in 1..=MAX_LENGTH {
            code = (code << 1) | bits.read(1)?;
            if code >= self.first[l] && code - self.first[l] < self.count[l] as u64 {
                return Some(self.symbols[self.start[l] + (code - self.first[l]) as usize]);
            }
        }
        None
    }
}

/// Decodes exactly `count` 16-bit values from one Huffman-coded block.
pub(crate) fn decode(src: &[u8], count: usize) -> Result<Vec<u16>, Fault> {
    let corrupt = |what: &str| Fault::Invalid(format!("corrupt Huffman stream: {what}"));
    if src.len() < 20 {
        return if count == 0 {
            Ok(Vec::new())
        } else {
            Err(corrupt("shorter than its 20-byte header"))
        };
    }
    let word = |i: usize| u32::from_le_bytes([src[i], src[i + 1], src[i + 2], src[i + 3]]) as usize;
    let (min, max, n_bits) = (word(0), word(4), word(12));
    if min > max || max >= SYMBOLS {
        return Err(corrupt("symbol range"));
    }
    let mut table = Bits {
        bytes: src,
        pos: 20 * 8,
        end: src.len() * 8,
    };
    let mut lengths = vec![0u8; max + 1];
    let mut symbol = min;
    while symbol <= max {
        let l = table
            .read(6)
            .ok_or_else(|| corrupt("code table cut short"))?;
        let zeros = if l == LONG_ZERO_RUN {
            table
                .read(8)
                .ok_or_else(|| corrupt("code table cut short"))? as usize
                + 6
        } else if l >= SHORT_ZERO_RUN {
            (l - SHORT_ZERO_RUN) as usize + 2
        } else {
            lengths[symbol] = l as u8;
            1
        };
        // A zero run may not run past the maximum symbol.
        if symbol + zeros > max + 1 {
            return Err(corrupt("zero run past the last symbol"));
        }
        symbol += zeros;
    }
    let code = Code::from_lengths(&lengths)?;
    // The coded bits start at the byte after the table.
    let data_start = table.pos.div_ceil(8);
    if data_start * 8 + n_bits > src.len() * 8 {
        return Err(corrupt("bit count exceeds the data"));
    }
    let mut bits = Bits {
        bytes: src,
        pos: data_start * 8,
        end: data_start * 8 + n_bits,
    };
    let mut out = Vec::with_capacity(count);
    while bits.pos < bits.end {
        let s = code
            .next_symbol(&mut bits)
            .ok_or_else(|| corrupt("invalid code"))?;
        if s as usize == max {
            // The run-length symbol: repeat the previous value an 8-bit count of times.
            let run = bits.read(8).ok_or_else(|| corrupt("run count cut short"))? as usize;
            let last = *out.last().ok_or_else(|| corrupt("run before any value"))?;
            if out.len() + run > count {
                return Err(corrupt("more values than expected"));
            }
            out.resize(out.len() + run, last);
        } else if out.len() < count {
            out.push(s as u16);
        } else {
            return Err(corrupt("more values than expected"));
        }
    }
    if out.len() != count {
        return Err(corrupt(&format!("{} values, expected {count}", out.len())));
    }
    Ok(out)
}
