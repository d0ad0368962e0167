//! `.npy` files of `f64` (`<f8`, little endian, C order), written into memory with `npyz`.

use npyz::WriterBuilder;

use crate::error::{Error, Result};

/// The bytes of a `.npy` file holding `data` in C order with the given `shape`.
/// `name` only goes into the error message.
pub(crate) fn f64_array(name: &str, shape: &[usize], data: &[f64]) -> Result<Vec<u8>> {
    let count: usize = shape.iter().product();
    if count != data.len() {
        return Err(Error::write(
            name,
            format!("{} values for the shape {shape:?}", data.len()),
        ));
    }
    let shape: Vec<u64> = shape.iter().map(|&n| n as u64).collect();
    let mut out = Vec::with_capacity(128 + 8 * data.len());
    let mut writer = npyz::WriteOptions::<f64>::new()
        .default_dtype()
        .shape(&shape)
        .writer(&mut out)
        .begin_nd()
        .map_err(|e| Error::write(name, e))?;
    writer
        .extend(data.iter().copied())
        .map_err(|e| Error::write(name, e))?;
    writer.finish().map_err(|e| Error::write(name, e))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_little_endian_f8_in_c_order_and_reads_back() {
        let bytes = f64_array("x.npy", &[2, 3], &[1.0, 2.0, 3.0, 4.0, 5.0, -0.5]).unwrap();
        assert_eq!(&bytes[..6], b"\x93NUMPY");
        let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        let header = std::str::from_utf8(&bytes[10..10 + header_len]).unwrap();
        assert!(header.contains("'descr': '<f8'"), "{header}");
        assert!(header.contains("'fortran_order': False"), "{header}");
        assert!(header.contains("'shape': (2, 3"), "{header}");
        let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
        assert_eq!(npy.shape(), &[2, 3]);
        assert_eq!(npy.order(), npyz::Order::C);
        assert_eq!(
            npy.into_vec::<f64>().unwrap(),
            vec![1.0, 2.0, 3.0, 4.0, 5.0, -0.5]
        );
    }

    #[test]
    fn a_wrong_count_is_an_error() {
        let e = f64_array("rho.npy", &[2, 2], &[1.0]).unwrap_err();
        assert!(e.to_string().contains("rho.npy"), "{e}");
    }
}
