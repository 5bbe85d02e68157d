//! Plain data shared by both evaluation paths: parameters, options, designs, atmosphere,
//! status flags and results.

pub mod atmosphere;
pub mod blade;
pub mod design;
pub mod exact;
pub mod mission;
pub mod mode;
pub mod options;
pub mod params;
pub mod reynolds;
pub mod schema;
pub mod spelling;
pub mod stations;
pub mod status;
pub mod table;
