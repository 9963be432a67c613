//! One text for an error and its causes, each cause once.

use std::error::Error;

/// The error's message followed by each of its causes (`Error::source`, in order) as
/// `message: cause: cause`, like anyhow's `{:#}`, except that a cause whose text the message
/// already holds is left out. Many errors both show their cause in their own message and return
/// it as their source (a `.tir` reader's `path: cannot read the file: {io error}`); printing both
/// would say the cause twice.
pub fn error_chain(error: &(dyn Error + 'static)) -> String {
    let mut text = error.to_string();
    let mut cause = error.source();
    while let Some(c) = cause {
        let shown = c.to_string();
        if !shown.is_empty() && !text.contains(&shown) {
            text.push_str(": ");
            text.push_str(&shown);
        }
        cause = c.source();
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fmt;
    use std::io;

    /// An error whose message may or may not show its source, as the readers' errors do.
    #[derive(Debug)]
    struct Wrapped {
        shows_cause: bool,
        cause: io::Error,
    }

    impl fmt::Display for Wrapped {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            if self.shows_cause {
                write!(f, "t.tir: cannot read the file: {}", self.cause)
            } else {
                write!(f, "t.tir: cannot read the file")
            }
        }
    }

    impl Error for Wrapped {
        fn source(&self) -> Option<&(dyn Error + 'static)> {
            Some(&self.cause)
        }
    }

    fn missing() -> io::Error {
        io::Error::new(io::ErrorKind::NotFound, "No such file or directory")
    }

    #[test]
    fn a_cause_the_message_already_shows_is_not_repeated() {
        let e = Wrapped {
            shows_cause: true,
            cause: missing(),
        };
        assert_eq!(
            error_chain(&e),
            "t.tir: cannot read the file: No such file or directory"
        );
    }

    #[test]
    fn a_cause_the_message_does_not_show_is_appended() {
        let e = Wrapped {
            shows_cause: false,
            cause: missing(),
        };
        assert_eq!(
            error_chain(&e),
            "t.tir: cannot read the file: No such file or directory"
        );
        assert_eq!(error_chain(&missing()), "No such file or directory");
    }
}
