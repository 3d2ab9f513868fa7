//! Fixed-length number arrays read exactly: serde's `[f64; N]` takes the first N elements of a
//! longer TOML array (the toml crate does not check for trailing elements), so
//! `position = [0, 2, 6.5, "junk"]` was read as `[0, 2, 6.5]`. These readers, used with
//! `#[serde(deserialize_with)]` on the raw fields, refuse any other length by name.

use serde::de::{Deserialize, Deserializer, Error};
use toml::Spanned;

/// Exactly `N` numbers.
struct Exact<const N: usize>([f64; N]);

impl<'de, const N: usize> Deserialize<'de> for Exact<N> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let values = Vec::<f64>::deserialize(deserializer)?;
        let found = values.len();
        let expected = format!("an array of {N} numbers");
        <[f64; N]>::try_from(values).map(Self).map_err(|_| D::Error::invalid_length(found, &expected.as_str()))
    }
}

fn unwrap<const N: usize>(value: Spanned<Exact<N>>) -> Spanned<[f64; N]> {
    let span = value.span();
    Spanned::new(span, value.into_inner().0)
}

/// A required spanned `[f64; N]`.
pub(crate) fn required<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<Spanned<[f64; N]>, D::Error> {
    Spanned::<Exact<N>>::deserialize(d).map(unwrap)
}

/// An optional spanned `[f64; N]` (with `#[serde(default)]`).
pub(crate) fn optional<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<Option<Spanned<[f64; N]>>, D::Error> {
    Ok(Option::<Spanned<Exact<N>>>::deserialize(d)?.map(unwrap))
}

/// A light's `vertices`: each point spanned, the list too.
type Points = Spanned<Vec<Spanned<[f64; 3]>>>;

/// An optional spanned list of spanned `[f64; 3]` (a light's vertices).
pub(crate) fn optional_points<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Points>, D::Error> {
    Ok(Option::<Spanned<Vec<Spanned<Exact<3>>>>>::deserialize(d)?.map(|list| {
        let span = list.span();
        Spanned::new(span, list.into_inner().into_iter().map(unwrap).collect())
    }))
}
