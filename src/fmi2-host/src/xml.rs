//! The one reader of the XML files an importer meets (the model description of an
//! FMU, the system structure of an SSP): their start tags in document order, with
//! attributes unescaped. Both formats are elements with attributes, so a flat list of
//! tags is all their readers need; quick-xml does the parsing (well-formedness,
//! quoting, entities and character references).

use quick_xml::events::Event;
use std::collections::BTreeMap;

/// A start (or empty-element) tag: its name and attributes.
#[derive(Clone, Debug, PartialEq)]
pub struct Tag {
    pub name: String,
    pub attributes: BTreeMap<String, String>,
    /// Byte offset of the tag in the document, for messages.
    pub at: usize,
}

impl Tag {
    pub fn attribute(&self, name: &str) -> Option<&str> {
        self.attributes.get(name).map(String::as_str)
    }
}

/// Where and why a document is not well-formed (the reason in quick-xml's words).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum XmlError {
    #[error("<{element}> at byte {at}: {reason}")]
    Attribute {
        element: String,
        at: usize,
        reason: String,
    },
    #[error("<{element}> at byte {at}, attribute {key}: {reason}")]
    Value {
        element: String,
        at: usize,
        key: String,
        reason: String,
    },
    #[error("not well-formed XML at byte {at}: {reason}")]
    NotWellFormed { at: u64, reason: String },
}

/// For readers that report their own errors as text (the SSP packager's checks).
impl From<XmlError> for String {
    fn from(e: XmlError) -> String {
        e.to_string()
    }
}

/// The start tags of `xml` in order (declarations, comments, text and end tags
/// skipped); an error names the byte where the document is not well-formed.
pub fn start_tags(xml: &str) -> Result<Vec<Tag>, XmlError> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut tags = Vec::new();
    loop {
        let at = reader.buffer_position() as usize;
        match reader.read_event() {
            Ok(Event::Start(e)) | Ok(Event::Empty(e)) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                let mut attributes = BTreeMap::new();
                for a in e.attributes() {
                    let a = a.map_err(|err| XmlError::Attribute {
                        element: name.clone(),
                        at,
                        reason: err.to_string(),
                    })?;
                    let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
                    let value = a
                        .unescape_value()
                        .map_err(|err| XmlError::Value {
                            element: name.clone(),
                            at,
                            key: key.clone(),
                            reason: err.to_string(),
                        })?
                        .into_owned();
                    attributes.insert(key, value);
                }
                tags.push(Tag {
                    name,
                    attributes,
                    at,
                });
            }
            Ok(Event::Eof) => break,
            Ok(_) => {}
            Err(e) => {
                return Err(XmlError::NotWellFormed {
                    at: reader.error_position(),
                    reason: e.to_string(),
                })
            }
        }
    }
    Ok(tags)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tags_and_attributes() {
        let tags = start_tags(
            "<?xml version=\"1.0\"?><!-- <x a=\"1\"> --><a b='1 &amp; 2' c=\"x&#10;y\"/><d></d>",
        )
        .unwrap();
        let names: Vec<&str> = tags.iter().map(|t| t.name.as_str()).collect();
        assert_eq!(names, ["a", "d"]);
        assert_eq!(tags[0].attributes["b"], "1 & 2");
        assert_eq!(tags[0].attributes["c"], "x\ny");
        assert_eq!(tags[0].at, 39, "the byte of its <");
        assert!(start_tags("<a b=1>").is_err(), "unquoted attribute");
        assert!(start_tags("<a b=\"1\"></c>").is_err(), "mismatched end tag");
        assert!(start_tags("<a b=\"&bogus;\"/>").is_err(), "unknown entity");
    }
}
