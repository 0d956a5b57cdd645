//! `geardyn designs list` and `geardyn designs show`.

use std::process::ExitCode;

use clap::Subcommand;

use geardyn::design::{Design, Joint, MassSource, StiffnessSource, builtin_names};
use geardyn::geometry::{PartMasses, build_machine, composite_saving, lumped_masses};
use geardyn::model::{Model, natural_frequencies_rad_s};
use geardyn::stiffness::MeshStiffness;
use geardyn::table::{Column, Table};

use super::common::{self, CliResult, Doing, Failure};

/// `geardyn designs ...`
#[derive(Debug, Subcommand)]
pub enum DesignsCommand {
    /// List the built-in designs.
    List,
    /// Show a design's parameters and derived quantities.
    Show {
        /// A built-in design name or a path to a design file.
        design: String,
        /// Also show the 3D parts' masses and inertias next to the model's.
        #[arg(long)]
        geometry: bool,
        /// Print the design as a TOML design file instead (a template to edit).
        #[arg(long)]
        toml: bool,
    },
}

/// Runs a `designs` subcommand.
pub fn run(cmd: DesignsCommand) -> CliResult {
    match cmd {
        DesignsCommand::List => {
            let mut table = Table::new(vec![
                Column::text("name", "name"),
                Column::text("joint", "joint"),
                Column::text("description", "description"),
            ]);
            for name in builtin_names() {
                let d = Design::builtin(&name)?;
                table.push(vec![
                    name.into(),
                    d.params().joint.as_str().into(),
                    d.params().description.clone().into(),
                ]);
            }
            print!("{}", table.to_terminal());
            println!(
                "\nShow one with `geardyn designs show NAME`; copy it with `--toml > my.toml`."
            );
        }
        DesignsCommand::Show {
            design,
            geometry,
            toml,
        } => {
            let d = common::load(&design)?;
            if toml {
                print!("{}", d.to_toml());
                return Ok(ExitCode::SUCCESS);
            }
            show(&d, geometry)?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The mesh stiffness the model uses (mean and first-harmonic ε), and what the geometry gives
/// beside the design file's law.
fn print_mesh_stiffness(d: &Design, m: &Model) {
    let p = d.params();
    let ph = &m.physical;
    let used = match p.mesh.stiffness_source {
        StiffnessSource::Law => {
            "the law k_m (1 + ε cos ω_e t) (mesh.stiffness_source = \"law\")".to_string()
        }
        StiffnessSource::Geometry => format!(
            "computed from the teeth and bodies, {} harmonics (mesh.stiffness_source = \"geometry\")",
            p.mesh.stiffness_harmonics
        ),
    };
    println!("  mesh stiffness          {used}");
    for j in 0..2 {
        println!(
            "    stage {}               mean {:.4e} N/m, ε {:.4}",
            j + 1,
            ph.mesh_stiffness_n_per_m[j],
            ph.mesh_stiffness_series[j].first_harmonic_amplitude()
        );
    }
    if p.mesh.stiffness_source == StiffnessSource::Law {
        if let Err(e) = d.check_stiffness_inputs() {
            println!("    from the geometry     not computed: {e}");
            return;
        }
        let computed = MeshStiffness::of(p);
        for (j, s) in computed.stages.iter().enumerate() {
            let f = s.fourier();
            println!(
                "    stage {} (geometry)    mean {:.4e} N/m, ε {:.4} (`geardyn mesh-stiffness`; \
                 the `{}-geometric` variant uses it)",
                j + 1,
                f.mean_n_per_m,
                f.series(1).first_harmonic_amplitude(),
                p.name
            );
        }
    }
}

fn show(d: &Design, with_geometry: bool) -> Result<(), Failure> {
    let p = d.params();
    println!("design {} ({})\n  {}\n", p.name, d.origin, p.description);
    // The machine is built when it is shown or when it gives the model's masses.
    let machine = if with_geometry || p.mass_source == MassSource::Geometry {
        Some(build_machine(d).doing("building the 3D parts")?)
    } else {
        None
    };
    // The model exactly as `simulate`, `modes` and every other command make it.
    let resolver = PartMasses {
        machine: machine.as_ref(),
    };
    let m = Model::of(d, p.joint, &resolver)?;
    let masses = m.physical.masses;
    let ph = &m.physical;
    let (me1, me2, _) = ph.equivalent_masses_kg();
    println!(
        "  gears: Z = {:?}, module {} mm, face width {} mm, {} train",
        p.gears.teeth,
        p.gears.module_m * 1e3,
        p.gears.face_width_m * 1e3,
        p.gear_train
    );
    println!(
        "  pitch radii r1..r4      {:?} mm",
        ph.pitch_radius_m.map(|r| (r * 1e6).round() / 1e3)
    );
    let source = match p.mass_source {
        MassSource::File => "the design file's (mass_source = \"file\")",
        MassSource::Geometry => "the 3D parts' (mass_source = \"geometry\")",
    };
    println!("  the model's masses, as every command uses them: {source}");
    let kg = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.5}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let kgm2 = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.4e}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    println!("  gear masses m1..m4      {} kg", kg(&masses.gear_mass_kg));
    println!(
        "  polar inertias I1..I4   {} kg m^2",
        kgm2(&masses.gear_inertia_kg_m2)
    );
    if masses.shaft_mass_kg != [0.0; 3] {
        println!(
            "  shaft bodies 1, 2, 4    {} kg, {} kg m^2 (shaft, journals, bearing inner rings)",
            kg(&masses.shaft_mass_kg),
            kgm2(&masses.shaft_inertia_kg_m2)
        );
    }
    println!(
        "  on x1, x2, x4           {} kg; rotors θ1, θ2, θ4 {} kg m^2",
        kg(&ph.body_mass_kg()),
        kgm2(&ph.rotor_inertia_kg_m2())
    );
    println!(
        "  box m5, base m6         {:.4} kg, {:.4} kg",
        ph.box_mass_kg, ph.base_mass_kg
    );
    println!(
        "  load                    T1 = {} N m at {} rpm, gravity {}",
        p.load.input_torque_n_m, p.load.input_speed_rpm, p.load.gravity
    );
    println!("\n  derived:");
    println!("  m_e1, m_e2              {me1:.6e} kg, {me2:.6e} kg");
    println!("  omega_n                 {:.1} rad/s", ph.omega_n_rad_s());
    println!(
        "  Omega_e1, Omega_e2      {:.5}, {:.5}",
        m.dimless.omega_mesh[0], m.dimless.omega_mesh[1]
    );
    println!(
        "  mesh frequencies        {:.1}, {:.1} rad/s",
        ph.mesh_frequency_rad_s[0], ph.mesh_frequency_rad_s[1]
    );
    print_mesh_stiffness(d, &m);
    for joint in [Joint::Flexible, Joint::Rigid] {
        let mj = Model::of(d, joint, &resolver)?;
        let f = natural_frequencies_rad_s(&mj.physical);
        println!(
            "  natural freq. ({:<8})  {} rad/s",
            joint.as_str(),
            f.iter()
                .map(|w| format!("{w:.1}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    if let (true, Some(machine)) = (with_geometry, &machine) {
        let parts = lumped_masses(machine);
        println!("\n  3D parts ({:?} gears):", p.geometry.gear_construction);
        let mut table = Table::new(vec![
            Column::text("body", "body"),
            Column::fixed("parts kg", "parts_mass_kg", 5),
            Column::fixed("model kg", "model_mass_kg", 5),
            Column::scientific("parts I kg m^2", "parts_inertia_kg_m2", 4),
            Column::scientific("model I kg m^2", "model_inertia_kg_m2", 4),
        ]);
        for i in 0..4 {
            table.push(vec![
                format!("gear {}", i + 1).into(),
                parts.gear_mass_kg[i].into(),
                masses.gear_mass_kg[i].into(),
                parts.gear_inertia_kg_m2[i].into(),
                masses.gear_inertia_kg_m2[i].into(),
            ]);
        }
        for (i, n) in [1, 2, 4].iter().enumerate() {
            table.push(vec![
                format!("shaft {n}").into(),
                parts.shaft_mass_kg[i].into(),
                masses.shaft_mass_kg[i].into(),
                parts.shaft_inertia_kg_m2[i].into(),
                masses.shaft_inertia_kg_m2[i].into(),
            ]);
        }
        print!("{}", table.to_terminal());
        println!(
            "  housing {:.3} kg (model m5 {:.3} kg), base {:.3} kg (model m6 {:.3} kg)",
            parts.box_mass_kg, ph.box_mass_kg, parts.base_mass_kg, ph.base_mass_kg
        );
        for i in 0..4 {
            let s = composite_saving(d, i).doing("building the gears")?;
            println!("  composite web saving, gear {}: {:.2} %", i + 1, 100.0 * s);
        }
    }
    Ok(())
}
