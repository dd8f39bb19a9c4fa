//! The SIL controller process: `frsmc-sil-controller --controller FILE --parent ADDR
//! [--idle SECONDS]` (docs/deploy.md). Exits 0 when stopped, idle or orphaned; 2 on an error.

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match frsmc_sil::serve::parse_args(&args).and_then(|o| frsmc_sil::serve::serve(&o)) {
        Ok(_) => {}
        Err(e) => {
            eprintln!("frsmc-sil-controller: {e}");
            std::process::exit(2);
        }
    }
}
