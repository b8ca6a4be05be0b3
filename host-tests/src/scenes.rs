pub fn run_named(_n:&str,_o:&std::path::Path)->Result<(),String>{Err("todo".into())}
