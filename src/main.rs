fn main() -> std::process::ExitCode {
    gelsim::cli::main()
}
