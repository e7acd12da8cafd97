//! The FMI 2.0 description of a model: the version-neutral description
//! ([`fmi_export::Description`]: checks, access tables, start values, output groups,
//! Model Exchange states) with the FMI 2.0 modelDescription.xml and its GUID.

use crate::xml;
use fmi_export::cache::CountsUsers;
use fmi_model::ModelDefinition;

/// A model definition checked for consistency, with its lookup tables, its FMI 2.0
/// modelDescription.xml and its GUID. FMI 2.0's variables are the definition's
/// scalars themselves, so every query of the neutral description is one of this one:
/// it dereferences to it.
#[derive(Debug)]
pub struct Description {
    pub base: fmi_export::Description,
    /// The `modelDescription.xml` without `generationDateAndTime`.
    pub xml: String,
    pub guid: String,
}

impl std::ops::Deref for Description {
    type Target = fmi_export::Description;
    fn deref(&self) -> &fmi_export::Description {
        &self.base
    }
}

impl CountsUsers for Description {
    fn users(&self) -> usize {
        self.base.users()
    }
}

impl Description {
    /// Checks the definition ([`fmi_export::Description::new`]) and writes its XML.
    pub fn new(definition: ModelDefinition) -> Result<Self, String> {
        Self::with_xml(fmi_export::Description::new(definition)?)
    }

    /// [`Description::new`] for a model also exported for Model Exchange, with its
    /// continuous states as (state, derivative) names in state-vector order
    /// ([`fmi_model::ContinuousModel::continuous_states`]).
    pub fn with_model_exchange(
        definition: ModelDefinition,
        states: Vec<(String, String)>,
    ) -> Result<Self, String> {
        Self::with_xml(fmi_export::Description::with_model_exchange(
            definition, states,
        )?)
    }

    /// The GUID hashes the document written with a placeholder GUID and no date.
    fn with_xml(base: fmi_export::Description) -> Result<Self, String> {
        let me = base.model_exchange.as_ref();
        let body = xml::model_description_of(&base.definition, me, "GUID", None);
        let guid = xml::guid_of(&body);
        let xml = xml::model_description_of(&base.definition, me, &guid, None);
        Ok(Description { base, xml, guid })
    }

    /// The model description with a generation date (xs:dateTime) inserted.
    pub fn xml_with_date(&self, date_time: &str) -> String {
        xml::model_description_of(
            &self.base.definition,
            self.base.model_exchange.as_ref(),
            &self.guid,
            Some(date_time),
        )
    }
}
