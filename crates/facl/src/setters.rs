//! [`setters!`]: the `with_*` builder methods of the parameter structs, one line
//! per field.

/// For each `$(#[doc])* name => field: Type;`, a by-value builder method
/// `#[must_use] pub fn name(mut self, field: Type) -> Self` that sets the field.
macro_rules! setters {
    ($($(#[$doc:meta])* $name:ident => $field:ident: $ty:ty;)*) => {
        $(
            $(#[$doc])*
            #[must_use]
            pub fn $name(mut self, $field: $ty) -> Self {
                self.$field = $field;
                self
            }
        )*
    };
}

pub(crate) use setters;
