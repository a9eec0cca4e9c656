//! The connections a co-simulation runs, from those an SSD declares: each end checked
//! against its component's connectors, the two types alike, and the conversion the value
//! goes through (the linear transformation, or the conversion between the two units).

use super::{Connection, Connector, ConnectorType, SystemStructure};
use crate::schema::attr;
use crate::ssc::Unit;
use crate::{Affine, SspError};

impl SystemStructure {
    /// The system's connections with their conversions, in the order declared; refused
    /// when an end names no component or connector, the two ends' types differ, a unit
    /// is not declared or not convertible, or a conversion would apply to a connector
    /// that is not Real.
    pub fn connections(&self) -> Result<Vec<crate::Connection>, SspError> {
        self.system
            .connections
            .iter()
            .map(|c| self.resolve(c))
            .collect()
    }

    fn resolve(&self, connection: &Connection) -> Result<crate::Connection, SspError> {
        let at = &connection.at;
        let end = |(component, connector): &(String, String),
                   element_attr: &str,
                   connector_attr: &str| {
            let c = self
                .system
                .components
                .iter()
                .find(|c| &c.name == component)
                .ok_or_else(|| {
                    at.error(format!(
                        "{element_attr}=\"{component}\": no component of that name"
                    ))
                })?;
            c.connectors
                .iter()
                .find(|k| &k.name == connector)
                .ok_or_else(|| {
                    at.error(format!(
                        "{connector_attr}=\"{connector}\": component '{component}' declares no connector of that name"
                    ))
                })
        };
        let start = end(
            &connection.start,
            attr::START_ELEMENT,
            attr::START_CONNECTOR,
        )?;
        let finish = end(&connection.end, attr::END_ELEMENT, attr::END_CONNECTOR)?;
        let described = format!(
            "{}.{} -> {}.{}",
            connection.start.0, connection.start.1, connection.end.0, connection.end.1
        );
        if let (Some(a), Some(b)) = (start.connector_type, finish.connector_type)
            && a != b
        {
            return Err(at.error(format!("{described}: type mismatch ({a:?} to {b:?})")));
        }
        let unit_conversion = match (&start.unit, &finish.unit) {
            (Some(a), Some(b)) if a != b && !connection.suppress_unit_conversion => Some(
                self.unit(a, start, &described, connection)?
                    .conversion_to(self.unit(b, finish, &described, connection)?)
                    .map_err(|e| at.error(format!("{described}: {e}")))?,
            ),
            _ => None,
        };
        let conversion = match (connection.transformation, unit_conversion) {
            (Some(_), Some(_)) => {
                return Err(at.error(format!(
                    "{described}: a linear transformation between connectors of different units \
                     ('{}' and '{}'): SSP 1.0 does not say clearly whether the unit conversion \
                     applies too; set suppressUnitConversion=\"true\" (the transformation alone) \
                     or remove the transformation (the unit conversion alone)",
                    start.unit.as_deref().unwrap_or(""),
                    finish.unit.as_deref().unwrap_or("")
                )));
            }
            (Some(t), None) | (None, Some(t)) => t,
            (None, None) => Affine::IDENTITY,
        };
        if !conversion.is_identity() && start.connector_type != Some(ConnectorType::Real) {
            return Err(at.error(format!(
                "{described}: a conversion applies only to Real connectors"
            )));
        }
        Ok(crate::Connection {
            from: (
                connection.start.0.clone().into(),
                connection.start.1.clone().into(),
            ),
            to: (
                connection.end.0.clone().into(),
                connection.end.1.clone().into(),
            ),
            conversion,
            origin: Some(connection.at.to_string()),
        })
    }

    /// The declared unit `name` of `connector`'s end of `connection`.
    fn unit(
        &self,
        name: &str,
        connector: &Connector,
        described: &str,
        connection: &Connection,
    ) -> Result<&Unit, SspError> {
        self.units.iter().find(|u| u.name == name).ok_or_else(|| {
            connection.at.error(format!(
                "{described}: unit '{name}' (of the connector at {}) is not declared in the SSD's Units",
                connector.at
            ))
        })
    }
}
